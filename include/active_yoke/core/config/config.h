// Every configuration schema at once, for the tools and tests. Nodes include only the schema they read.
#pragma once

#include "active_yoke/core/config/config_error.h"
#include "active_yoke/core/config/controller_config.h"
#include "active_yoke/core/config/factories.h"
#include "active_yoke/core/config/package_root.h"
#include "active_yoke/core/config/scenario_config.h"
#include "active_yoke/core/config/yoke_config.h"
