#pragma once
// nav-render: debug pictures of a bundle. The app's main() only forwards to nav_render_main;
// tests call the same functions with argument arrays and string streams.

#include <iosfwd>
#include <string>
#include <vector>

namespace nav::cli {

struct RenderCliOptions {
  std::string bundle_dir;
  std::string output_path;  ///< .svg or .png
  std::string layers;       ///< "a,b,c", "all", or empty for the default set
  std::string shape = "default";
  std::vector<std::string> robot_at;  ///< "X,Y,DEG" each
  std::string view;                   ///< "X0,Y0,X1,Y1" in mm, or empty for the whole table
  double px_per_mm = 0.3;
  bool bare = false;
};

/// `nav-render`: reads the bundle, renders the picture and writes it atomically; errors (a bad
/// bundle, an unknown layer or shape, a bad pose) go to `err` with exit code 2.
int run_render(const RenderCliOptions& options, std::ostream& out, std::ostream& err);

/// Parses `nav-render` arguments (argv[0] is the program name) and runs it.
int nav_render_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace nav::cli
