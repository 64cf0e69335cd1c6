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
    sub->add_option("--config", config_path_, "TOML file overriding any subset of the defaults")->check(CLI::ExistingFile);
    sub->add_flag("--markdown", markdown_, "print the parameter table (markdown) instead");
    AddPluginOption(sub, plugins);
    return sub;
  }

  int Run(int, char**) override {
    StudyConfig c = LoadStudyConfig(config_path_);
    if (markdown_) {
      std::cout << "| key | value | unit | range | meaning | source |\n|---|---|---|---|---|---|\n";
      MarkdownWriter w(std::cout);
      c.visit(w);
    } else {
      std::cout << "# hydroarc effective configuration" << (config_path_.empty() ? " (defaults)" : " of " + config_path_)
                << "\n# every key is optional in a --config file; units in brackets; pressures absolute\n"
                << ToToml(c);
    }
    return 0;
  }

 private:
  std::string config_path_;
  bool markdown_ = false;
};

}  // namespace

std::unique_ptr<Command> MakeConfigCommand() { return std::make_unique<ConfigCommand>(); }

}  // namespace hydroarc::cli
