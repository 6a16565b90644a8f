#pragma once
// PNG encoding of a Cairo RGB24 image with libpng: one fixed filter (Up) and zlib level 6, about
// 3.5x faster than cairo_surface_write_to_png for the same size, which keeps a full table at
// 1 px/mm well under a second. No time stamp or text chunks: the same pixels give the same bytes.

#include <cairo.h>

#include <string>

namespace nav::render {

/// Appends the PNG of an RGB24 image surface to `out`; false when libpng fails.
bool encode_png_rgb24(cairo_surface_t* image, std::string& out);

}  // namespace nav::render
