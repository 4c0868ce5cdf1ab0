// sekiryu schema: the scene schema as users and the docs see it (libsim scene.h).
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include "commands.h"
#include "sekiryu/sim/scene.h"

namespace sekiryu::app {
namespace {

struct SchemaArgs {
  std::string docs, table, expand;
};

std::string read_text(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path + ": cannot open");
  std::ostringstream t;
  t << in.rdbuf();
  return t.str();
}

int run_schema(const SchemaArgs& a) {
  if (!a.table.empty()) std::fputs(scene_key_table(a.table).c_str(), stdout);
  if (!a.expand.empty()) std::fputs(write_scene(load_scene(a.expand), {"every key of " + a.expand, {}}).c_str(), stdout);
  if (!a.docs.empty()) {
    const std::string old = read_text(a.docs), fresh = update_scene_docs(old, a.docs);
    if (fresh == old) {
      std::printf("%s: the key tables are up to date\n", a.docs.c_str());
      return 0;
    }
    const std::string tmp = a.docs + ".tmp";
    {
      std::ofstream out(tmp, std::ios::binary);
      out << fresh;
      if (!out.flush()) throw InputError(tmp + ": cannot write");
    }
    std::filesystem::rename(tmp, a.docs);
    std::printf("%s: key tables rewritten from the schema\n", a.docs.c_str());
  }
  if (a.table.empty() && a.expand.empty() && a.docs.empty())
    throw InputError("schema: give --table SECTION, --expand SCENE or --docs FILE");
  return 0;
}

}  // namespace

std::function<int()> add_schema(CLI::App& app) {
  auto a = std::make_shared<SchemaArgs>();
  auto* c = app.add_subcommand("schema", "The scene schema: key tables, a scene with every key, the docs");
  c->add_option("--table", a->table, "print the key table of a section (top, eos, materials[i], ...)");
  c->add_option("--expand", a->expand, "print SCENE with every key written out (defaults included)");
  c->add_option("--docs", a->docs, "rewrite the generated key tables of a Markdown file (docs/scene.md)");
  return [a] { return run_schema(*a); };
}

}  // namespace sekiryu::app
