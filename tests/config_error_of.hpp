#pragma once
// Shared by the config tests: the message a TOML text (read as "my.toml" over the defaults)
// is refused with, or "" if the study config accepts it.

#include <string>

#include <toml++/toml.h>

#include "hydroarc/bench/core/config_io.hpp"
#include "hydroarc/bench/core/study_config.hpp"

namespace hydroarc {

inline std::string ErrorOf(const std::string& toml_text) {
  try {
    StudyConfig c;
    ApplyToml(toml::parse(toml_text), "my.toml", c);
    CheckStudyConfig(c, "my.toml");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return {};
}

}  // namespace hydroarc
