// toml++'s parser and printer, compiled once for every user of
// korevo/config/toml_table.hpp (which includes toml++ with TOML_HEADER_ONLY 0).
#define TOML_IMPLEMENTATION
#include "korevo/config/toml_table.hpp"
