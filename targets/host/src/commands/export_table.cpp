// `rprime export-table`: a trained table as a flash slot image and C array.
#include "common.hpp"

#include <memory>

#include "rprime/host/cli.hpp"
#include "rprime/host/export_table.hpp"

namespace rprime::host::cli {

command add_export_table(CLI::App& app) {
  struct export_table_opts {
    export_options opts;  // the image to write
    std::uint32_t generation = 0;  // --generation, when given
  };
  auto o = std::make_shared<export_table_opts>();
  CLI::App* sub = app.add_subcommand("export-table",
                                      "write a trained table as a flash slot image (+ C array) for the Cortex-M firmware");
  sub->add_option("POLICY", o->opts.policy,
                  "policy file saved by rprime train/run (the paper's 65-state agent or the default 195-state learner)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("FILE", o->opts.out, "slot image to write; the C array goes to FILE.c")->required();
  CLI::Option* generation = sub->add_option("--generation", o->generation,
                                         "generation to stamp (the firmware boots the valid slot with the newest, modulo 2^32)");
  sub->add_option("--slot-size", o->opts.slot_size,
                  "flash slot (sector) size in bytes (default: the firmware's slot for the table: 1280 for 65 "
                  "states, 3328 for 195)")
      ->check(CLI::Range(std::size_t{16}, std::size_t{1} << 20));
  return {sub, [o, generation](std::ostream& out, std::ostream& err) {
    export_options xt = o->opts;
    if (generation->count() > 0) xt.generation = o->generation;
    std::uint32_t stamped = 0;
    std::size_t slot_bytes = 0;
    const auto s = export_table(xt, stamped, &slot_bytes);
    if (!s) return usage(err, s.error().message);
    out << xt.out << ": slot image, generation " << stamped << ", " << slot_bytes << " bytes; " << xt.out
        << ".c: C array\n";
    return exit_ok;
  }};
}

}  // namespace rprime::host::cli
