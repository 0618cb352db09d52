// sealdec view DIR -o OUT.html: one self-contained HTML page to look at the parts in a
// browser, offline.

#include "commands.h"
#include "sealdec/html_view.h"
#include "sealdec/output_folder.h"

namespace sealdec::cli {

void addViewCommand(CLI::App& app, int& /*status*/) {
  auto* cmd = app.add_subcommand("view", "Write a self-contained HTML viewer (WebGL) of a decomposition's parts");
  struct Args {
    std::string dir, out, title;
    double explode = 0.5;
    bool force = false;
  };
  auto args = std::make_shared<Args>();
  cmd->add_option("dir", args->dir, "Output folder of sealdec decompose (part-000.obj, ..., report.json)")->required();
  cmd->add_option("-o,--output", args->out, "HTML file to write")->required();
  cmd->add_option("--explode", args->explode, "Initial explode factor, in [0, 2]")
      ->check(CLI::Range(0.0, 2.0))
      ->capture_default_str();
  cmd->add_option("--title", args->title, "Page title (default: the folder's name)");
  cmd->add_flag("--force", args->force, "Replace OUT.html even when it is not a page sealdec wrote");
  cmd->callback([args] {
    checkOutputFile(args->out, OutputFileKind::Html, {}, args->force);
    HtmlViewOptions o;
    o.explode = args->explode;
    if (!args->title.empty()) o.title = args->title;
    writeDecompositionView(args->dir, args->out, o);
  });
}

}  // namespace sealdec::cli
