// The shipped FlightGear protocol files against the bridge's reader, field by field (read here a second time with
// tinyxml2 directly, so a file and the code cannot drift apart); the datagram codec against FlightGear's own rules
// (generic.cxx: wire = offset + property * factor on output, property = offset + wire * factor on input, each value
// through the chunk's printf format); malformed datagrams and protocol files refused with what is wrong; the
// flight state decoded into SI units.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <tinyxml2.h>

#include "active_yoke/core/flightgear/flight_state.h"
#include "active_yoke/core/flightgear/generic_codec.h"
#include "active_yoke/core/flightgear/generic_protocol.h"

namespace fg = active_yoke::flightgear;

namespace {

const std::string kProtocolDir = std::string(ACTIVE_YOKE_SOURCE_DIR) + "/flightgear/Protocol/";

std::string fileText(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The chunks of a file as the test reads them, independently of the bridge's reader.
struct RawChunk { std::string node, type, format; };
std::vector<RawChunk> rawChunks(const std::string& path, const char* block) {
  tinyxml2::XMLDocument doc;
  EXPECT_EQ(doc.LoadFile(path.c_str()), tinyxml2::XML_SUCCESS) << path;
  std::vector<RawChunk> out;
  const auto* b = doc.FirstChildElement("PropertyList")->FirstChildElement("generic")->FirstChildElement(block);
  for (const auto* c = b->FirstChildElement("chunk"); c; c = c->NextSiblingElement("chunk")) {
    out.push_back({c->FirstChildElement("node")->GetText(), c->FirstChildElement("type")->GetText(),
                   c->FirstChildElement("format")->GetText()});
  }
  return out;
}

fg::ChunkType typeOf(const std::string& t) {
  if (t == "bool") return fg::ChunkType::kBool;
  if (t == "float") return fg::ChunkType::kFloat;
  if (t == "double") return fg::ChunkType::kDouble;
  return fg::ChunkType::kInt;
}

// What FlightGear 2020.3 writes for one output chunk (gen_message_ascii), spelled out here.
std::string flightgearField(const RawChunk& c, double v) {
  char buf[64];
  if (c.type == "bool") std::snprintf(buf, sizeof buf, c.format.c_str(), v != 0.0);
  else if (c.type == "float") std::snprintf(buf, sizeof buf, c.format.c_str(), static_cast<float>(v));
  else if (c.type == "double") std::snprintf(buf, sizeof buf, c.format.c_str(), v);
  else std::snprintf(buf, sizeof buf, c.format.c_str(), static_cast<int>(v));
  return buf;
}

std::string errorOf(const std::string& xml, fg::Direction d = fg::Direction::kOutput) {
  try {
    fg::parseGenericProtocol(xml, d, "t.xml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

std::string protocolWith(const std::string& chunks, const std::string& extra = "") {
  return "<PropertyList><generic><output><var_separator>,</var_separator><line_separator>newline</line_separator>" +
         extra + chunks + "</output></generic></PropertyList>";
}

}  // namespace

TEST(FlightGearProtocol, ShippedFilesAgreeWithTheReaderFieldByField) {
  struct File { const char* name; const char* block; fg::Direction d; };
  for (const File& f : {File{"active_yoke-out.xml", "output", fg::Direction::kOutput},
                        File{"active_yoke-in.xml", "input", fg::Direction::kInput},
                        File{"active_yoke-in-ap.xml", "input", fg::Direction::kInput}}) {
    SCOPED_TRACE(f.name);
    const std::string path = kProtocolDir + f.name;
    const fg::GenericProtocol p = fg::loadGenericProtocol(path, f.d);
    // FlightGear's reader (expat) refuses "--" inside a comment (XML 1.0, 2.5) where tinyxml2 takes it: FlightGear
    // 2020.3 then drops the link with "not well-formed (invalid token)", as it did with an fgfs option quoted there.
    const std::string text = fileText(path);
    for (std::size_t at = text.find("<!--"); at != std::string::npos; at = text.find("<!--", at + 4)) {
      const std::size_t end = text.find("-->", at + 4);
      ASSERT_NE(end, std::string::npos);
      EXPECT_EQ(text.substr(at + 4, end - at - 4).find("--"), std::string::npos) << "a comment holds '--'";
    }
    const std::vector<RawChunk> raw = rawChunks(path, f.block);
    ASSERT_EQ(p.chunks.size(), raw.size());
    EXPECT_EQ(p.var_separator, ",");
    EXPECT_EQ(p.line_separator, "\n");
    for (std::size_t i = 0; i < raw.size(); ++i) {
      EXPECT_EQ(p.chunks[i].node, raw[i].node);
      EXPECT_EQ(p.chunks[i].type, typeOf(raw[i].type)) << raw[i].node;
      EXPECT_EQ(p.chunks[i].format, raw[i].format);
      EXPECT_EQ(p.chunks[i].factor, 1.0);
      EXPECT_EQ(p.chunks[i].offset, 0.0);
    }
  }
}

TEST(FlightGearProtocol, OutputDatagramIsWhatFlightGearWritesAndReadsBack) {
  const std::string path = kProtocolDir + "active_yoke-out.xml";
  const fg::GenericProtocol p = fg::loadGenericProtocol(path, fg::Direction::kOutput);
  const std::vector<RawChunk> raw = rawChunks(path, "output");
  // A C172 in cruise with the autopilot on: every chunk a value of its type.
  std::vector<double> v(p.chunks.size());
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = p.chunks[i].type == fg::ChunkType::kBool ? static_cast<double>(i % 2) : -0.8 + 0.37 * static_cast<double>(i);
  }
  std::string expected;
  for (std::size_t i = 0; i < raw.size(); ++i) expected += (i ? "," : "") + flightgearField(raw[i], v[i]);
  expected += "\n";
  char buf[512];
  const int n = fg::writeDatagram(p, v.data(), v.size(), buf, sizeof buf);
  ASSERT_GT(n, 0);
  EXPECT_EQ(std::string(buf, static_cast<std::size_t>(n)), expected);

  std::vector<double> back(p.chunks.size(), -99.0);
  ASSERT_TRUE(fg::readDatagram(p, expected.data(), expected.size(), back.data(), back.size()).ok());
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_NEAR(back[i], v[i], 0.5e-3) << p.chunks[i].node;
}

TEST(FlightGearProtocol, InputDatagramIsReadByFlightGearAsTheValueSent) {
  const fg::GenericProtocol p = fg::loadGenericProtocol(kProtocolDir + "active_yoke-in.xml", fg::Direction::kInput);
  ASSERT_EQ(p.chunks.size(), 1u);
  const double elevator = -0.2468;
  char buf[64];
  const int n = fg::writeDatagram(p, &elevator, 1, buf, sizeof buf);
  ASSERT_GT(n, 0);
  EXPECT_STREQ(buf, "-0.2468\n");
  // FlightGear's parse_message_ascii: strip the line separator, strtod, offset + wire * factor.
  std::string line(buf, static_cast<std::size_t>(n));
  line.pop_back();
  EXPECT_DOUBLE_EQ(static_cast<float>(0.0 + std::strtod(line.c_str(), nullptr) * 1.0), static_cast<float>(elevator));
}

TEST(FlightGearProtocol, FactorAndOffsetAreUndoneInBothDirections) {
  const std::string chunk =
      "<chunk><node>/a</node><type>double</type><format>%.6f</format><factor>2.5</factor><offset>-3</offset></chunk>"
      "<chunk><node>/b</node><type>int</type><format>%d</format><factor>10</factor></chunk>"
      "<chunk><node>/c</node><type>bool</type><format>%d</format><factor>7</factor><offset>4</offset></chunk>";
  const fg::GenericProtocol out = fg::parseGenericProtocol(protocolWith(chunk), fg::Direction::kOutput, "t.xml");
  const double v[3] = {1.2, 4.0, 1.0};
  char buf[128];
  ASSERT_GT(fg::writeDatagram(out, v, 3, buf, sizeof buf), 0);
  // FlightGear writes offset + property * factor; a bool has neither factor nor offset.
  EXPECT_STREQ(buf, "0.000000,40,1\n");
  double back[3];
  ASSERT_TRUE(fg::readDatagram(out, buf, std::strlen(buf), back, 3).ok());
  EXPECT_NEAR(back[0], 1.2, 1e-9);
  EXPECT_NEAR(back[1], 4.0, 1e-12);
  EXPECT_EQ(back[2], 1.0);

  std::string in_xml = protocolWith(chunk);
  for (const char* from : {"<output>", "</output>"}) {
    const std::string to = std::string(from).replace(std::string(from).find("output"), 6, "input");
    in_xml.replace(in_xml.find(from), std::strlen(from), to);
  }
  const fg::GenericProtocol in = fg::parseGenericProtocol(in_xml, fg::Direction::kInput, "t.xml");
  ASSERT_GT(fg::writeDatagram(in, v, 3, buf, sizeof buf), 0);
  // So that FlightGear, reading offset + wire * factor, gets the property: wire = (1.2 + 3) / 2.5 = 1.68.
  EXPECT_STREQ(buf, "1.680000,0,1\n");
}

TEST(FlightGearProtocol, MalformedDatagramsAreRefusedWithTheirCause) {
  const fg::GenericProtocol p = fg::loadGenericProtocol(kProtocolDir + "active_yoke-out.xml", fg::Direction::kOutput);
  double v[fg::FlightStateDecoder::kMaxChunks];
  auto errorFor = [&](const std::string& d) { return fg::readDatagram(p, d.data(), d.size(), v, 64).error; };
  const std::string good = "100.000,33.8400,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n";
  EXPECT_EQ(errorFor(good), fg::DatagramError::kNone);
  EXPECT_EQ(errorFor(good.substr(0, good.size() - 1)), fg::DatagramError::kNoLineSeparator);
  EXPECT_EQ(errorFor("100.000,33.8400,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500\n"), fg::DatagramError::kFieldCount);
  EXPECT_EQ(errorFor("100.000,33.8400,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000,7\n"), fg::DatagramError::kFieldCount);
  EXPECT_EQ(errorFor("100.000,abc,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n"), fg::DatagramError::kNotANumber);
  EXPECT_EQ(errorFor("100.000,,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n"), fg::DatagramError::kNotANumber);
  EXPECT_EQ(errorFor("100.000,33.84,0.000,1.5,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n"), fg::DatagramError::kNotANumber);
  EXPECT_EQ(errorFor("nan,33.8400,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n"), fg::DatagramError::kNonFinite);
  EXPECT_EQ(errorFor("100,inf,0.000,1,0,-0.1200,0.0000,0.0500,0,0,2.500,-1.000\n"), fg::DatagramError::kNonFinite);
  EXPECT_EQ(errorFor(std::string(5000, '1') + "\n"), fg::DatagramError::kTooLong);
  static const char kNul[] = "100.000,33.84\0,0.000,1,0,-0.12,0,0.05,0,0,2.500,-1.000\n";
  EXPECT_EQ(errorFor(std::string(kNul, sizeof kNul - 1)), fg::DatagramError::kNotANumber);
  EXPECT_EQ(errorFor(""), fg::DatagramError::kNoLineSeparator);
}

TEST(FlightGearProtocol, BadProtocolFilesAreRefusedNamingWhatIsWrong) {
  const std::string ok = "<chunk><node>/a</node><type>float</type><format>%.3f</format></chunk>";
  EXPECT_EQ(errorOf(protocolWith(ok)), "");
  EXPECT_NE(errorOf(protocolWith(ok, "<binary_mode>true</binary_mode>")).find("binary_mode"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith("<chunk><node>/a</node><type>float</type><format>%s</format></chunk>"))
                .find("format '%s' must hold exactly one conversion"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith("<chunk><node>/a</node><type>float</type><format>%f %f</format></chunk>"))
                .find("(/a): format '%f %f'"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith("<chunk><node>/a</node><type>bool</type><format>%.2f</format></chunk>"))
                .find("for type bool"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith("<chunk><node>/a</node><type>quad</type></chunk>")).find("unknown <type> 'quad'"),
            std::string::npos);
  EXPECT_NE(errorOf(protocolWith("<chunk><node>/a</node><type>float</type><format>%f</format><factor>x</factor>"
                                 "</chunk>")).find("<factor> 'x' is not a finite number"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith(ok), fg::Direction::kInput).find("no <generic><input> block"), std::string::npos);
  EXPECT_NE(errorOf("<PropertyList><generic>").find("not well-formed"), std::string::npos);
  EXPECT_NE(errorOf(protocolWith("")).find("no <chunk>"), std::string::npos);
  // A chunk without type and format is an int with "%d", as in FlightGear.
  const fg::GenericProtocol p = fg::parseGenericProtocol(protocolWith("<chunk><node>/n</node></chunk>"),
                                                         fg::Direction::kOutput, "t.xml");
  EXPECT_EQ(p.chunks[0].type, fg::ChunkType::kInt);
  EXPECT_EQ(p.chunks[0].format, "%d");
}

TEST(FlightGearProtocol, SeparatorsAsFlightGearSpellsThem) {
  EXPECT_EQ(fg::separatorFromXml("newline"), "\n");
  EXPECT_EQ(fg::separatorFromXml("tab"), "\t");
  EXPECT_EQ(fg::separatorFromXml("space"), " ");
  EXPECT_EQ(fg::separatorFromXml("\\t"), "\t");
  EXPECT_EQ(fg::separatorFromXml("\\x41;"), "A;");
  EXPECT_EQ(fg::separatorFromXml("\\101"), "A");
  EXPECT_EQ(fg::separatorFromXml("\\\\"), "\\");
  EXPECT_EQ(fg::separatorFromXml("|"), "|");
  // An input protocol's line separator gets FlightGear's appended newline.
  std::string xml = protocolWith("<chunk><node>/a</node><type>float</type><format>%f</format></chunk>");
  xml.replace(xml.find("<output>"), 8, "<input>");
  xml.replace(xml.find("</output>"), 9, "</input>");
  xml.replace(xml.find("newline"), 7, ";");
  EXPECT_EQ(fg::parseGenericProtocol(xml, fg::Direction::kInput, "t.xml").line_separator, ";\n");
}

TEST(FlightGearFlightState, DecodesTheShippedOutputIntoSiUnits) {
  const fg::GenericProtocol p = fg::loadGenericProtocol(kProtocolDir + "active_yoke-out.xml", fg::Direction::kOutput);
  fg::FlightStateDecoder decoder(p, fg::FlightProperties{});
  const std::string d = "100.000,33.8400,0.250,1,0,-0.1200,0.0300,0.0500,0,0,2.500,-1.000\n";
  fg::FlightState s;
  ASSERT_TRUE(decoder.decode(d.data(), d.size(), &s).ok());
  EXPECT_NEAR(s.airspeed, 100.0 * 1852.0 / 3600.0, 1e-9);
  EXPECT_NEAR(s.q, 33.84 * 47.88025898, 1e-6);
  EXPECT_TRUE(s.q_from_fdm);
  EXPECT_DOUBLE_EQ(s.stall_warning, 0.25);
  EXPECT_TRUE(s.ap_pitch);
  EXPECT_FALSE(s.ap_roll);
  EXPECT_DOUBLE_EQ(s.elevator, -0.12);
  EXPECT_DOUBLE_EQ(s.aileron, 0.03);
  EXPECT_DOUBLE_EQ(s.elevator_trim, 0.05);
  EXPECT_FALSE(s.on_ground);
  EXPECT_FALSE(s.paused);
  ASSERT_TRUE(s.has_attitude);
  EXPECT_NEAR(s.pitch, 2.5 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(s.roll, -M_PI / 180.0, 1e-12);
}

TEST(FlightGearFlightState, WithoutQbarTheDynamicPressureIsHalfRhoZeroVSquared) {
  const std::string xml = protocolWith(
      "<chunk><node>/velocities/airspeed-kt</node><type>float</type><format>%.3f</format></chunk>");
  const fg::GenericProtocol p = fg::parseGenericProtocol(xml, fg::Direction::kOutput, "t.xml");
  fg::FlightProperties props;
  props = fg::FlightProperties{"/velocities/airspeed-kt", "", "", "", "", "", "", "", "", "", "", ""};
  fg::FlightStateDecoder decoder(p, props);
  fg::FlightState s;
  ASSERT_TRUE(decoder.decode("120.000\n", 8, &s).ok());
  const double v = 120.0 * 0.514444444444;
  EXPECT_NEAR(s.q, 0.5 * 1.225 * v * v, 1e-3);  // 2 kPa at 120 kt
  EXPECT_FALSE(s.q_from_fdm);
}

TEST(FlightGearFlightState, ImplausibleValuesAndMissingPropertiesAreRefused) {
  const fg::GenericProtocol p = fg::loadGenericProtocol(kProtocolDir + "active_yoke-out.xml", fg::Direction::kOutput);
  fg::FlightStateDecoder decoder(p, fg::FlightProperties{});
  fg::FlightState s;
  s.airspeed = 7.0;
  const std::string stall = "100.000,33.8400,1.500,1,0,-0.1200,0.0300,0.0500,0,0,2.500,-1.000\n";
  const fg::DecodeResult r = decoder.decode(stall.data(), stall.size(), &s);
  EXPECT_EQ(r.error, fg::StateError::kOutOfRange);
  EXPECT_STREQ(r.field, "stall_warning");
  EXPECT_DOUBLE_EQ(r.value, 1.5);
  EXPECT_EQ(s.airspeed, 7.0);  // untouched
  const std::string elevator = "100.000,33.8400,0.0,1,0,-3.0,0.0300,0.0500,0,0,2.500,-1.000\n";
  EXPECT_STREQ(decoder.decode(elevator.data(), elevator.size(), &s).field, "elevator");

  fg::FlightProperties other;
  other.ap_pitch_engaged = "/autopilot/locks/altitude";
  try {
    fg::FlightStateDecoder bad(p, other);
    FAIL() << "a property that is not in the file was taken";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("ap_pitch_engaged = '/autopilot/locks/altitude' is not a <node>"),
              std::string::npos) << e.what();
  }
  fg::FlightProperties not_bool;
  not_bool.ap_pitch_engaged = "/sim/alarms/stall-warning";
  EXPECT_THROW(fg::FlightStateDecoder(p, not_bool), std::runtime_error);
}
