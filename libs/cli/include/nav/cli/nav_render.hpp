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
  bool px_per_mm_given = false;  ///< else the collision view fits its zoom to about 1000 px
  bool bare = false;
  std::string from, to;           ///< "X,Y" in mm or a goal name (path layer)
  std::string goal;               ///< goal name (nf layer, samples view)
  std::string trajectory;         ///< nav-run --log file (trajectory layer)
  int every = 20;                 ///< robot outline every N log rows
  std::string view_kind = "map";  ///< map, collision or samples
  std::string pose;               ///< "X,Y,DEG" (collision and samples views)
  std::string wheels;             ///< "VL,VR" in mm/s (collision and samples views)
  std::string sampling = "all";
  std::string ranking = "dwa";
  int resolution = 21;
};

/// `nav-render`: reads the bundle, renders the picture and writes it atomically; errors (a bad
/// bundle, an unknown layer or shape, a bad pose) go to `err` with exit code 2.
int run_render(const RenderCliOptions& options, std::ostream& out, std::ostream& err);

/// Parses `nav-render` arguments (argv[0] is the program name) and runs it.
int nav_render_main(int argc, const char* const* argv, std::ostream& out, std::ostream& err);

}  // namespace nav::cli
