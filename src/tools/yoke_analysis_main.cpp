// yoke_analysis: robustness analysis of the yoke loop on the core library, no ROS master needed.
//   freqresp   admittance theta_y / C_p (Figs. 4 and 12) and the fidelity band
//   margin     robust stability margin in (dJp, dJa) (Figs. 9, 13, 14), continuous mu or exact discrete loop
//   ja-limit   smallest apparent inertia stable for every pilot of an envelope
//   synth      structured H-infinity synthesis of the 2nd-order inner controller, written as controller YAML
//   controller the inner controller's gains per input and the nominal loop's stability
//   tradeoff   felt fidelity band against margins and Ja limit for the PD and H-inf families (the front)
//   modes      frequencies of the modes that go unstable (clench, mu peak) against the detector band
// Exit codes: 0 done, 1 usage or configuration error (the message names the option or key), 2 I/O error.
#include <iostream>
#include <stdexcept>

#include <CLI/CLI.hpp>

#include "yoke_analysis.h"

int main(int argc, char** argv) {
  CLI::App app{"Robustness analysis of the active yoke loop (paper secs. 3.4 and 4); no ROS needed."};
  app.require_subcommand(1);
  int exit_code = 0;
  yoke_analysis::addFreqresp(app, argv[0], &exit_code);
  yoke_analysis::addMargin(app, argv[0], &exit_code);
  yoke_analysis::addJaLimit(app, argv[0], &exit_code);
  yoke_analysis::addSynth(app, argv[0], &exit_code);
  yoke_analysis::addControllerInfo(app, argv[0], &exit_code);
  yoke_analysis::addTradeoff(app, argv[0], &exit_code);
  yoke_analysis::addModes(app, argv[0], &exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const active_yoke::ConfigError& e) {
    std::cerr << "yoke_analysis: configuration error: " << e.what() << "\n";
    return 1;
  } catch (const std::invalid_argument& e) {
    std::cerr << "yoke_analysis: invalid input: " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "yoke_analysis: " << e.what() << "\n";
    return 2;
  }
  return exit_code;
}
