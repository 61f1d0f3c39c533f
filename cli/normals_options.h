// The options that make a normals request (normals/io/file_normals.h), registered the same way, with the same
// meaning and defaults, by every command that computes normals from a file: compute, compare, render, demo.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "normals/io/file_normals.h"

namespace normals::cli {

struct NormalsOptions {
  std::string method = "angle";          // a registered method (normals/methods.h)
  std::optional<double> crease;          // degrees in [0, 180]; none: no crease angle
  bool ignore_smoothing_groups = false;  // OBJ `s` groups are sharp edges unless set
  bool keep_sharp_from_normals = false;  // every edge across which the file's normals differ stays sharp
  bool ignore_normal_splits = false;     // welded copies with different normals are not kept sharp
  std::string sharp_edges_file;          // more sharp edges, two 0-based vertex indices a line
  std::optional<double> weld;            // relative weld tolerance; default exact
  bool no_weld = false;                  // compute over the file's vertices as they are
  bool orient = false;                   // consistent face orientation first
  int threads = 0;                       // 0: all cores
};

// Which optional options a command takes besides method and crease.
struct NormalsOptionSet {
  bool sharp_sources = true;    // --ignore-smoothing-groups, --keep-sharp-from-normals, --ignore-normal-splits
  bool sharp_edge_file = true;  // --sharp-edges
  bool weld_and_orient = true;
  bool threads = true;
  bool exact = false;  // --weighting exact (analytic surfaces' own normals: render)
  std::string method_flag = "-w,--weighting,--method";
};

// The options registered, so that a command can tell which were given.
struct NormalsOptionHandles {
  CLI::Option* method = nullptr;
  CLI::Option* crease = nullptr;
  std::vector<CLI::Option*> all;  // every one registered, method and crease included
  bool any_given() const;
};

NormalsOptionHandles add_normals_options(CLI::App& command, NormalsOptions& options, const NormalsOptionSet& set = {});

// The request the options make. Reads the --sharp-edges file (IoError naming it), checks its indices against
// the file's vertex count. The method must not be "exact".
io::NormalsRequest normals_request(const NormalsOptions& options, std::size_t vertex_count);

// A CLI validator for a number in [low, high]; unlike CLI::Range it refuses NaN.
CLI::Validator number_in(double low, double high);

}  // namespace normals::cli
