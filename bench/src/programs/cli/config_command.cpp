// hydroarc config: the full effective configuration as TOML, or its parameter table.
#include <iostream>

#include "cli/command.hpp"
#include "cli/options.hpp"
#include "hydroarc/bench/core/config_io.hpp"

namespace hydroarc::cli {
namespace {

class ConfigCommand : public Command {
 public:
  CLI::App* Declare(CLI::App& app) override {
    CLI::App* sub = app.add_subcommand("config", "print the full effective configuration (TOML)");
    AddConfigOption(sub, config_paths_, "TOML file overriding any subset of the defaults");
    sub->add_flag("--markdown", markdown_, "print the parameter table (markdown) instead");
    AddPluginOption(sub, plugins);
    return sub;
  }

  int Run(int, char**) override {
    StudyConfig c = LoadStudyConfig(config_paths_);
    // The programs' defaults and the structs' values: the plug-ins' tables are registered by now.
    const ValueTexts defaults = ValueTextsOf(DefaultStudyConfig()), structs = ValueTextsOf(StudyConfig{});
    if (markdown_) {
      std::cout << "| key | value | unit | range | meaning | source |\n|---|---|---|---|---|---|\n";
      MarkdownWriter w(std::cout);
      c.visit(w);
    } else {
      const std::string of =
          config_paths_.empty() ? std::string(" (defaults)") : " of " + ConfigFilesName(config_paths_);
      std::cout << "# hydroarc effective configuration" << of
                << "\n# every key is optional in a --config file; units in brackets; pressures absolute; each note gives "
                   "the key's meaning and the source of its default value, and a value the config changed its default\n"
                << ToToml(c, true, &defaults, &structs);
    }
    return 0;
  }

 private:
  std::vector<std::string> config_paths_;
  bool markdown_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeConfigCommand() { return std::make_unique<ConfigCommand>(); }

}  // namespace hydroarc::cli
