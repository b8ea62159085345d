// isph show: a case file with every setting resolved, ready to edit and run.
#include <cstdio>
#include <memory>
#include <string>

#include "commands.hpp"
#include "isph/case/case.hpp"

namespace isph::cli {

Command add_show(CLI::App& app, SharedOptions& shared) {
  auto show_name = std::make_shared<std::string>();
  auto* show = app.add_subcommand("show", "print a case file with every setting, ready to edit and run");
  show->add_option("case", *show_name, "a built-in case name or a case file")->required();
  show->add_option("--set", shared.sets, "override a setting: key=value (repeatable)")->take_all();
  return {show, [show_name, &shared] {
            const auto params = isph::load_case(*show_name, shared.sets);
            std::printf("# %s, every setting resolved. Run it with: isph run FILE\n%s", params.source().c_str(),
                        isph::io::to_toml(params, isph::case_schema()).c_str());
            return 0;
          }};
}

}  // namespace isph::cli
