#include "plantshadow/flow/flow_render.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>

#include <cairo-svg.h>
#include <cairo.h>

namespace plantshadow {
namespace {

struct SurfaceDeleter {
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
};
struct ContextDeleter {
  void operator()(cairo_t* c) const { cairo_destroy(c); }
};
using SurfacePtr = std::unique_ptr<cairo_surface_t, SurfaceDeleter>;
using ContextPtr = std::unique_ptr<cairo_t, ContextDeleter>;

cairo_status_t AppendToString(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

// The plan's extent (hall plus every zone) and the world -> pixel mapping.
struct Canvas {
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;
  double ppm = 40, border = 40;
  int width = 0, height = 0;

  double Px(double x) const { return border + (x - min_x) * ppm; }
  double Py(double y) const { return border + (max_y - y) * ppm; }
};

Canvas MakeCanvas(const FlowLayout& layout, const FlowRenderOptions& o) {
  Canvas c;
  c.min_x = 0.0;
  c.min_y = 0.0;
  c.max_x = layout.hall.length;
  c.max_y = layout.hall.width;
  for (const FacilityZone& z : layout.zones) {
    for (const Eigen::Vector2d& p : z.Corners(z.margin)) {
      c.min_x = std::min(c.min_x, p.x());
      c.min_y = std::min(c.min_y, p.y());
      c.max_x = std::max(c.max_x, p.x());
      c.max_y = std::max(c.max_y, p.y());
    }
  }
  c.border = o.border_px;
  const double longer = std::max(c.max_x - c.min_x, c.max_y - c.min_y);
  c.ppm = std::min(o.pixels_per_metre, (o.max_pixels - 2.0 * c.border) / std::max(longer, 1e-3));
  c.width = static_cast<int>(std::ceil((c.max_x - c.min_x) * c.ppm + 2.0 * c.border));
  c.height = static_cast<int>(std::ceil((c.max_y - c.min_y) * c.ppm + 2.0 * c.border + 24.0));
  return c;
}

void PolygonPath(cairo_t* cr, const Canvas& c, const std::array<Eigen::Vector2d, 4>& pts) {
  cairo_move_to(cr, c.Px(pts[0].x()), c.Py(pts[0].y()));
  for (size_t i = 1; i < pts.size(); ++i) cairo_line_to(cr, c.Px(pts[i].x()), c.Py(pts[i].y()));
  cairo_close_path(cr);
}

void DrawHall(cairo_t* cr, const Canvas& c, const FlowLayout& layout) {
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  cairo_set_source_rgb(cr, 0.96, 0.96, 0.95);
  cairo_rectangle(cr, c.Px(0), c.Py(layout.hall.width), layout.hall.length * c.ppm, layout.hall.width * c.ppm);
  cairo_fill_preserve(cr);
  cairo_set_source_rgb(cr, 0.35, 0.35, 0.35);
  cairo_set_line_width(cr, 2.0);
  cairo_stroke(cr);
  cairo_set_source_rgb(cr, 0.55, 0.55, 0.55);
  for (const Column& col : layout.hall.columns) {
    cairo_rectangle(cr, c.Px(col.centre.x() - 0.5 * col.size.x()), c.Py(col.centre.y() + 0.5 * col.size.y()),
                    col.size.x() * c.ppm, col.size.y() * c.ppm);
    cairo_fill(cr);
  }
}

void DrawFacilities(cairo_t* cr, const Canvas& c, const FlowLayout& layout) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, std::clamp(0.3 * c.ppm, 9.0, 16.0));
  for (const FacilityZone& z : layout.zones) {
    PolygonPath(cr, c, z.Corners(0.0));
    cairo_set_source_rgba(cr, 0.12, 0.30, 0.65, 0.10);
    cairo_fill_preserve(cr);
    cairo_set_source_rgb(cr, 0.12, 0.30, 0.65);
    cairo_set_line_width(cr, 2.0);
    cairo_stroke(cr);
    const double dash[] = {5.0, 4.0};
    cairo_set_dash(cr, dash, 2, 0.0);
    cairo_set_line_width(cr, 1.0);
    PolygonPath(cr, c, z.Corners(z.margin));
    cairo_stroke(cr);
    cairo_set_dash(cr, nullptr, 0, 0.0);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, z.name.c_str(), &ext);
    const double tx = c.Px(z.centre.x()) - 0.5 * ext.width - ext.x_bearing;
    const double ty = c.Py(z.centre.y()) - 0.5 * ext.height - ext.y_bearing;
    cairo_set_source_rgba(cr, 1, 1, 1, 0.75);
    cairo_rectangle(cr, tx + ext.x_bearing - 2, ty + ext.y_bearing - 2, ext.width + 4, ext.height + 4);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.05, 0.12, 0.35);
    cairo_move_to(cr, tx, ty);
    cairo_show_text(cr, z.name.c_str());
  }
}

void DrawCaption(cairo_t* cr, const Canvas& c, const std::string& text) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13.0);
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_move_to(cr, c.border, c.height - 12.0);
  cairo_show_text(cr, text.c_str());
}

// A perceptual-ish ramp (dark purple -> red -> yellow), v in [0, 1].
void HeatColour(double v, double* r, double* g, double* b) {
  static const double kStops[5][3] = {{0.10, 0.05, 0.30}, {0.45, 0.05, 0.50}, {0.85, 0.20, 0.25},
                                      {0.98, 0.55, 0.05}, {0.99, 0.95, 0.35}};
  const double s = std::clamp(v, 0.0, 1.0) * 4.0;
  const int i = std::min(static_cast<int>(s), 3);
  const double f = s - i;
  *r = kStops[i][0] + f * (kStops[i + 1][0] - kStops[i][0]);
  *g = kStops[i][1] + f * (kStops[i + 1][1] - kStops[i][1]);
  *b = kStops[i][2] + f * (kStops[i + 1][2] - kStops[i][2]);
}

void BlurAxis(std::vector<double>* grid, int nx, int ny, const std::vector<double>& kernel, bool along_x) {
  const int radius = static_cast<int>(kernel.size() / 2);
  std::vector<double> out(grid->size(), 0.0);
  const int n_outer = along_x ? ny : nx, n_inner = along_x ? nx : ny;
  for (int o = 0; o < n_outer; ++o) {
    for (int i = 0; i < n_inner; ++i) {
      double acc = 0.0;
      for (int k = -radius; k <= radius; ++k) {
        const int j = i + k;
        if (j < 0 || j >= n_inner) continue;
        const size_t idx = along_x ? static_cast<size_t>(o) * nx + j : static_cast<size_t>(j) * nx + o;
        acc += kernel[static_cast<size_t>(k + radius)] * (*grid)[idx];
      }
      out[along_x ? static_cast<size_t>(o) * nx + i : static_cast<size_t>(i) * nx + o] = acc;
    }
  }
  *grid = std::move(out);
}

}  // namespace

Status FlowRenderOptions::Check() const {
  if (!(pixels_per_metre > 0.0) || !(cell_size > 0.0) || !(blur_sigma >= 0.0) || !(border_px >= 0.0) ||
      !(max_sample_weight_s > 0.0) || max_pixels < 100) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "flow render: pixels_per_metre, cell_size, max_sample_weight_s must be > 0, blur_sigma and "
                     "border_px >= 0, max_pixels >= 100");
  }
  return Status::Ok();
}

Result<std::string> RenderHeatmapPng(const FlowLayout& layout, const RtlsTrace& trace, const FlowRenderOptions& o) {
  PS_RETURN_IF_ERROR(o.Check());
  const Canvas c = MakeCanvas(layout, o);
  // Dwell density grid.
  const int nx = std::max(1, static_cast<int>(std::ceil((c.max_x - c.min_x) / o.cell_size)));
  const int ny = std::max(1, static_cast<int>(std::ceil((c.max_y - c.min_y) / o.cell_size)));
  std::vector<double> grid(static_cast<size_t>(nx) * ny, 0.0);
  for (const TagTrack& track : trace.tracks) {
    const auto& s = track.samples;
    for (size_t i = 0; i < s.size(); ++i) {
      const double w = i + 1 < s.size() ? std::min(s[i + 1].t - s[i].t, o.max_sample_weight_s) : 0.0;
      const int gx = static_cast<int>(std::floor((s[i].x - c.min_x) / o.cell_size));
      const int gy = static_cast<int>(std::floor((s[i].y - c.min_y) / o.cell_size));
      if (gx < 0 || gy < 0 || gx >= nx || gy >= ny) continue;
      grid[static_cast<size_t>(gy) * nx + gx] += w;
    }
  }
  const double sigma_cells = o.blur_sigma / o.cell_size;
  if (sigma_cells > 0.3) {
    const int radius = static_cast<int>(std::ceil(3.0 * sigma_cells));
    std::vector<double> kernel(static_cast<size_t>(2 * radius + 1));
    double sum = 0.0;
    for (int k = -radius; k <= radius; ++k) {
      sum += kernel[static_cast<size_t>(k + radius)] = std::exp(-0.5 * k * k / (sigma_cells * sigma_cells));
    }
    for (double& k : kernel) k /= sum;
    BlurAxis(&grid, nx, ny, kernel, true);
    BlurAxis(&grid, nx, ny, kernel, false);
  }
  const double d_max = *std::max_element(grid.begin(), grid.end());
  SurfacePtr heat(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, nx, ny));
  if (cairo_surface_status(heat.get()) != CAIRO_STATUS_SUCCESS) {
    return MakeError(ErrorCode::kInternal, "heatmap: cannot create a " + std::to_string(nx) + "x" + std::to_string(ny) +
                                               " image surface");
  }
  cairo_surface_flush(heat.get());
  unsigned char* data = cairo_image_surface_get_data(heat.get());
  const int stride = cairo_image_surface_get_stride(heat.get());
  const double d_ref = d_max / 1000.0;
  for (int gy = 0; gy < ny; ++gy) {
    uint32_t* row = reinterpret_cast<uint32_t*>(data + static_cast<ptrdiff_t>(ny - 1 - gy) * stride);
    for (int gx = 0; gx < nx; ++gx) {
      const double d = grid[static_cast<size_t>(gy) * nx + gx];
      double v = d_max > 0.0 ? std::log1p(d / d_ref) / std::log1p(d_max / d_ref) : 0.0;
      if (v < 0.05) {
        row[gx] = 0;
        continue;
      }
      double r, g, b;
      HeatColour(v, &r, &g, &b);
      const double a = std::min(0.85, 0.25 + v);
      const auto channel = [](double x) { return static_cast<uint32_t>(std::lround(std::clamp(x, 0.0, 1.0) * 255.0)); };
      row[gx] = channel(a) << 24 | channel(r * a) << 16 | channel(g * a) << 8 | channel(b * a);
    }
  }
  cairo_surface_mark_dirty(heat.get());

  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, c.width, c.height));
  ContextPtr cr(cairo_create(surface.get()));
  DrawHall(cr.get(), c, layout);
  cairo_save(cr.get());
  cairo_translate(cr.get(), c.Px(c.min_x), c.Py(c.max_y));
  cairo_scale(cr.get(), o.cell_size * c.ppm, o.cell_size * c.ppm);
  cairo_set_source_surface(cr.get(), heat.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr.get());
  cairo_restore(cr.get());
  DrawFacilities(cr.get(), c, layout);
  char caption[200];
  std::snprintf(caption, sizeof(caption), "%s: dwell density (log scale, peak %.0f s per %.2f m cell), %lld samples",
                layout.plant_name.c_str(), d_max, o.cell_size, static_cast<long long>(trace.SampleCount()));
  DrawCaption(cr.get(), c, caption);
  cairo_surface_flush(surface.get());
  std::string png;
  const cairo_status_t st = cairo_surface_write_to_png_stream(surface.get(), AppendToString, &png);
  if (st != CAIRO_STATUS_SUCCESS) {
    return MakeError(ErrorCode::kInternal, std::string("heatmap: PNG encoding failed: ") + cairo_status_to_string(st));
  }
  return png;
}

Result<std::string> RenderSpaghettiSvg(const FlowLayout& layout, const RtlsTrace& trace, const FlowRenderOptions& o) {
  PS_RETURN_IF_ERROR(o.Check());
  const Canvas c = MakeCanvas(layout, o);
  std::string svg;
  const double legend_h = 16.0 * static_cast<double>(std::min<size_t>(trace.tracks.size(), 40));
  {
    SurfacePtr surface(cairo_svg_surface_create_for_stream(AppendToString, &svg, c.width + 160.0,
                                                           std::max<double>(c.height, legend_h + 2 * c.border)));
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      return MakeError(ErrorCode::kInternal, "spaghetti: cannot create an SVG surface");
    }
    ContextPtr cr(cairo_create(surface.get()));
    DrawHall(cr.get(), c, layout);
    DrawFacilities(cr.get(), c, layout);
    cairo_set_line_join(cr.get(), CAIRO_LINE_JOIN_ROUND);
    cairo_set_line_cap(cr.get(), CAIRO_LINE_CAP_ROUND);
    cairo_select_font_face(cr.get(), "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    cairo_set_font_size(cr.get(), 12.0);
    const size_t n = trace.tracks.size();
    for (size_t k = 0; k < n; ++k) {
      const auto& s = trace.tracks[k].samples;
      // Hue around the circle, golden-ratio spaced so neighbours differ.
      const double h = std::fmod(0.618033988749895 * static_cast<double>(k), 1.0) * 6.0;
      const double x = 1.0 - std::abs(std::fmod(h, 2.0) - 1.0);
      double rgb[3] = {0, 0, 0};
      const int sector = static_cast<int>(h);
      const double table[6][3] = {{1, x, 0}, {x, 1, 0}, {0, 1, x}, {0, x, 1}, {x, 0, 1}, {1, 0, x}};
      for (int i = 0; i < 3; ++i) rgb[i] = 0.8 * table[sector % 6][i];
      cairo_set_source_rgba(cr.get(), rgb[0], rgb[1], rgb[2], 0.8);
      cairo_set_line_width(cr.get(), 1.5);
      if (!s.empty()) {
        cairo_move_to(cr.get(), c.Px(s[0].x), c.Py(s[0].y));
        double lx = s[0].x, ly = s[0].y;
        for (size_t i = 1; i < s.size(); ++i) {
          if (std::hypot(s[i].x - lx, s[i].y - ly) < 0.1 && i + 1 < s.size()) continue;
          cairo_line_to(cr.get(), c.Px(s[i].x), c.Py(s[i].y));
          lx = s[i].x;
          ly = s[i].y;
        }
        cairo_stroke(cr.get());
      }
      if (k < 40) {
        const double ly = c.border + 16.0 * static_cast<double>(k);
        cairo_rectangle(cr.get(), c.width + 10.0, ly - 9.0, 18.0, 4.0);
        cairo_fill(cr.get());
        cairo_set_source_rgb(cr.get(), 0.1, 0.1, 0.1);
        cairo_move_to(cr.get(), c.width + 34.0, ly);
        cairo_show_text(cr.get(), trace.tracks[k].tag.c_str());
      }
    }
    DrawCaption(cr.get(), c, layout.plant_name + ": product paths (" + std::to_string(n) + " tags)");
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      return MakeError(ErrorCode::kInternal, "spaghetti: SVG encoding failed");
    }
  }
  return svg;
}

}  // namespace plantshadow
