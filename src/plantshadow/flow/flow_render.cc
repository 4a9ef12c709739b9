#include "plantshadow/flow/flow_render.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <limits>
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
  c.height = static_cast<int>(std::ceil((c.max_y - c.min_y) * c.ppm + 2.0 * c.border + 44.0));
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

double Overlap(const LabelPlace& a, const LabelRequest& ra, const LabelPlace& b, const LabelRequest& rb) {
  const double ox = std::min(a.x + ra.w, b.x + rb.w) - std::max(a.x, b.x);
  const double oy = std::min(a.y + ra.h, b.y + rb.h) - std::max(a.y, b.y);
  return ox > 0 && oy > 0 ? ox * oy : 0.0;
}

// The facilities' outlines, then their names placed by PlaceLabels.
void DrawFacilities(cairo_t* cr, const Canvas& c, const FlowLayout& layout) {
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, std::clamp(0.3 * c.ppm, 9.0, 16.0));
  std::vector<LabelRequest> requests;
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
    LabelRequest r;
    r.x = c.Px(z.centre.x());
    r.y = c.Py(z.centre.y());
    r.w = ext.width + 4.0;
    r.h = ext.height + 4.0;
    r.ax0 = r.ay0 = std::numeric_limits<double>::infinity();
    r.ax1 = r.ay1 = -std::numeric_limits<double>::infinity();
    for (const Eigen::Vector2d& p : z.Corners(0.0)) {
      r.ax0 = std::min(r.ax0, c.Px(p.x()));
      r.ax1 = std::max(r.ax1, c.Px(p.x()));
      r.ay0 = std::min(r.ay0, c.Py(p.y()));
      r.ay1 = std::max(r.ay1, c.Py(p.y()));
    }
    requests.push_back(r);
  }
  const std::vector<LabelPlace> places = PlaceLabels(requests, c.width, c.height);
  for (size_t i = 0; i < places.size(); ++i) {
    const LabelRequest& r = requests[i];
    const LabelPlace& p = places[i];
    const std::string& name = layout.zones[i].name;
    cairo_text_extents_t ext;
    cairo_text_extents(cr, name.c_str(), &ext);
    if (p.moved) {  // leader line from the label's nearest edge point to the facility centre
      cairo_set_source_rgb(cr, 0.05, 0.12, 0.35);
      cairo_set_line_width(cr, 0.8);
      cairo_move_to(cr, std::clamp(r.x, p.x, p.x + r.w), std::clamp(r.y, p.y, p.y + r.h));
      cairo_line_to(cr, r.x, r.y);
      cairo_stroke(cr);
    }
    cairo_set_source_rgba(cr, 1, 1, 1, 0.8);
    cairo_rectangle(cr, p.x, p.y, r.w, r.h);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.05, 0.12, 0.35);
    cairo_move_to(cr, p.x + 2.0 - ext.x_bearing, p.y + 2.0 - ext.y_bearing);
    cairo_show_text(cr, name.c_str());
  }
}

// A scale bar of a round length (1, 2, 5, 10 ... m) near 1/5 of the plan's width, bottom left.
void DrawScaleBar(cairo_t* cr, const Canvas& c) {
  const double target = 0.2 * (c.max_x - c.min_x);
  double len = 1.0;
  for (const double step : {1.0, 2.0, 5.0, 10.0, 20.0, 50.0, 100.0, 200.0}) {
    if (step <= target) len = step;
  }
  const double x0 = c.border, y0 = c.height - 34.0;
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 2.0);
  cairo_move_to(cr, x0, y0 - 4.0);
  cairo_line_to(cr, x0, y0);
  cairo_line_to(cr, x0 + len * c.ppm, y0);
  cairo_line_to(cr, x0 + len * c.ppm, y0 - 4.0);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  char text[32];
  std::snprintf(text, sizeof(text), "%g m", len);
  cairo_move_to(cr, x0 + len * c.ppm + 6.0, y0 + 3.0);
  cairo_show_text(cr, text);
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

// Vertices of the spaghetti paths when every vertex is >= step from the last one.
int64_t CountVertices(const RtlsTrace& trace, double step) {
  int64_t n = 0;
  for (const TagTrack& track : trace.tracks) {
    const auto& s = track.samples;
    if (s.empty()) continue;
    double lx = s[0].x, ly = s[0].y;
    n += 2;
    for (size_t i = 1; i + 1 < s.size(); ++i) {
      if (std::hypot(s[i].x - lx, s[i].y - ly) < step) continue;
      lx = s[i].x;
      ly = s[i].y;
      ++n;
    }
  }
  return n;
}

// The decimation step of the spaghetti paths: min_step (a fraction of a pixel's
// worth of detail), doubled until the drawing has at most max_vertices vertices
// (a long trace would otherwise make a file of hundreds of MB of noise
// scribbles at the stand-stills; issue 18). At most 8 doublings.
double SpaghettiStep(const RtlsTrace& trace, double min_step, int64_t max_vertices) {
  double step = min_step;
  for (int i = 0; i < 8 && CountVertices(trace, step) > max_vertices; ++i) step *= 2.0;
  return step;
}

// The colour bar right of the plan: the ramp from the drawn threshold (v = 0.05)
// to the peak, ticks at the dwell values of HeatmapTicks, in s per cell.
void DrawColourBar(cairo_t* cr, const Canvas& c, double d_max, double cell_size) {
  const double x0 = c.width + 16.0, top = c.border + 20.0, h = std::max(120.0, c.height - 2.0 * c.border - 80.0);
  const double d_ref = d_max / 1000.0;
  const auto v_of = [&](double d) { return std::log1p(d / d_ref) / std::log1p(d_max / d_ref); };
  const auto y_of = [&](double v) { return top + h * (1.0 - (v - 0.05) / 0.95); };
  for (int i = 0; i < 100; ++i) {
    const double v = 0.05 + 0.95 * (i + 0.5) / 100.0;
    double r, g, b;
    HeatColour(v, &r, &g, &b);
    cairo_set_source_rgb(cr, r, g, b);
    cairo_rectangle(cr, x0, y_of(0.05 + 0.95 * (i + 1) / 100.0), 16.0, h / 100.0 + 0.5);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
  cairo_set_line_width(cr, 1.0);
  cairo_rectangle(cr, x0, top, 16.0, h);
  cairo_stroke(cr);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 11.0);
  for (const double d : HeatmapTicks(d_max)) {
    const double y = y_of(v_of(d));
    cairo_move_to(cr, x0 + 16.0, y);
    cairo_line_to(cr, x0 + 21.0, y);
    cairo_stroke(cr);
    char text[32];
    std::snprintf(text, sizeof(text), d >= 10.0 ? "%.0f s" : "%.2g s", d);
    cairo_move_to(cr, x0 + 24.0, y + 4.0);
    cairo_show_text(cr, text);
  }
  char title[64];
  std::snprintf(title, sizeof(title), "dwell per %.2f m cell", cell_size);
  cairo_move_to(cr, x0 - 6.0, top - 8.0);
  cairo_show_text(cr, title);
}

}  // namespace

ProductStyle ProductStyleOf(size_t k) {
  // Tableau 10 (Stone, 2016): ten hues chosen to be told apart, also by most colour-blind viewers.
  static const unsigned kPalette[10] = {0x4E79A7, 0xF28E2B, 0xE15759, 0x76B7B2, 0x59A14F,
                                        0xEDC948, 0xB07AA1, 0xFF9DA7, 0x9C755F, 0xBAB0AC};
  const unsigned rgb = kPalette[k % 10];
  ProductStyle s;
  s.r = ((rgb >> 16) & 0xFF) / 255.0;
  s.g = ((rgb >> 8) & 0xFF) / 255.0;
  s.b = (rgb & 0xFF) / 255.0;
  s.dash = static_cast<int>((k / 10) % 4);
  return s;
}

std::vector<LabelPlace> PlaceLabels(const std::vector<LabelRequest>& labels, double width, double height) {
  std::vector<LabelPlace> placed;
  for (size_t i = 0; i < labels.size(); ++i) {
    const LabelRequest& r = labels[i];
    const double cx = r.x - 0.5 * r.w, cy = r.y - 0.5 * r.h;
    const LabelPlace candidates[] = {{cx, cy, false},
                                     {cx, r.ay0 - r.h - 2.0, true},
                                     {cx, r.ay1 + 2.0, true},
                                     {r.ax0 - r.w - 2.0, cy, true},
                                     {r.ax1 + 2.0, cy, true}};
    LabelPlace best = candidates[0];
    double best_overlap = std::numeric_limits<double>::infinity();
    for (const LabelPlace& cand : candidates) {
      if (cand.x < 0 || cand.y < 0 || cand.x + r.w > width || cand.y + r.h > height) continue;
      double overlap = 0.0;
      for (size_t j = 0; j < placed.size(); ++j) overlap += Overlap(cand, r, placed[j], labels[j]);
      if (overlap < best_overlap) {
        best_overlap = overlap;
        best = cand;
      }
      if (overlap == 0.0) break;
    }
    placed.push_back(best);
  }
  return placed;
}

std::vector<double> HeatmapTicks(double d_max) {
  std::vector<double> ticks;
  if (!(d_max > 0.0)) return ticks;
  const double d_ref = d_max / 1000.0;
  const double v_min = 0.05;  // below it the heatmap is transparent
  for (double d = d_max; ; d /= 10.0) {
    if (std::log1p(d / d_ref) / std::log1p(d_max / d_ref) < v_min) break;
    ticks.push_back(d);
  }
  return ticks;
}

Status FlowRenderOptions::Check() const {
  if (!(pixels_per_metre > 0.0) || !(cell_size > 0.0) || !(blur_sigma >= 0.0) || !(border_px >= 0.0) ||
      !(max_sample_weight_s > 0.0) || max_pixels < 100 || max_path_vertices < 1000) {
    return MakeError(ErrorCode::kInvalidArgument,
                     "flow render: pixels_per_metre, cell_size, max_sample_weight_s must be > 0, blur_sigma and "
                     "border_px >= 0, max_pixels >= 100, max_path_vertices >= 1000");
  }
  return Status::Ok();
}

// Seconds of dwell per cell of `c` (each sample weighs the time to the next one,
// at most max_sample_weight_s), blurred by a Gaussian of blur_sigma metres.
struct DwellGrid {
  int nx = 1, ny = 1;
  std::vector<double> seconds;  // row gy from the hall's min y, gy * nx + gx
};

DwellGrid MakeDwellGrid(const Canvas& c, const RtlsTrace& trace, const FlowRenderOptions& o) {
  DwellGrid out;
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
  out.nx = nx;
  out.ny = ny;
  out.seconds = std::move(grid);
  return out;
}

// The grid as a transparent-to-hot ARGB image (log scale; cells under 5 % of
// the peak left transparent), row 0 the hall's max y.
Result<SurfacePtr> HeatSurface(const DwellGrid& dwell, double d_max) {
  const int nx = dwell.nx, ny = dwell.ny;
  const std::vector<double>& grid = dwell.seconds;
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
  return heat;
}

Result<std::string> RenderHeatmapPng(const FlowLayout& layout, const RtlsTrace& trace, const FlowRenderOptions& o) {
  PS_RETURN_IF_ERROR(o.Check());
  const Canvas c = MakeCanvas(layout, o);
  const DwellGrid grid = MakeDwellGrid(c, trace, o);
  const double d_max = *std::max_element(grid.seconds.begin(), grid.seconds.end());
  auto heat_or = HeatSurface(grid, d_max);
  if (!heat_or.ok()) return heat_or.error();
  SurfacePtr heat = std::move(*heat_or);

  constexpr int kBarWidth = 150;  // the colour bar right of the plan
  SurfacePtr surface(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, c.width + kBarWidth, c.height));
  ContextPtr cr(cairo_create(surface.get()));
  cairo_set_source_rgb(cr.get(), 1, 1, 1);
  cairo_paint(cr.get());
  DrawHall(cr.get(), c, layout);
  cairo_save(cr.get());
  cairo_translate(cr.get(), c.Px(c.min_x), c.Py(c.max_y));
  cairo_scale(cr.get(), o.cell_size * c.ppm, o.cell_size * c.ppm);
  cairo_set_source_surface(cr.get(), heat.get(), 0, 0);
  cairo_pattern_set_filter(cairo_get_source(cr.get()), CAIRO_FILTER_BILINEAR);
  cairo_paint(cr.get());
  cairo_restore(cr.get());
  DrawFacilities(cr.get(), c, layout);
  DrawScaleBar(cr.get(), c);
  DrawColourBar(cr.get(), c, d_max, o.cell_size);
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
  const double legend_h = 16.0 * static_cast<double>(std::min<size_t>(trace.tracks.size(), 41));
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
    const double step = SpaghettiStep(trace, std::max(0.1, 2.0 / c.ppm), o.max_path_vertices);
    for (size_t k = 0; k < n; ++k) {
      const auto& s = trace.tracks[k].samples;
      const ProductStyle style = ProductStyleOf(k);
      static const double kDashes[4][2] = {{0, 0}, {8, 4}, {2, 3}, {10, 3}};
      cairo_set_source_rgba(cr.get(), style.r, style.g, style.b, 0.85);
      cairo_set_line_width(cr.get(), 1.5);
      cairo_set_dash(cr.get(), kDashes[style.dash], style.dash == 0 ? 0 : 2, 0.0);
      if (!s.empty()) {
        cairo_move_to(cr.get(), c.Px(s[0].x), c.Py(s[0].y));
        double lx = s[0].x, ly = s[0].y;
        for (size_t i = 1; i < s.size(); ++i) {
          if (std::hypot(s[i].x - lx, s[i].y - ly) < step && i + 1 < s.size()) continue;
          cairo_line_to(cr.get(), c.Px(s[i].x), c.Py(s[i].y));
          lx = s[i].x;
          ly = s[i].y;
        }
        cairo_stroke(cr.get());
      }
      if (k < 40) {
        const double ly = c.border + 16.0 * static_cast<double>(k);
        cairo_set_line_width(cr.get(), 3.0);
        cairo_move_to(cr.get(), c.width + 10.0, ly - 4.0);
        cairo_line_to(cr.get(), c.width + 30.0, ly - 4.0);
        cairo_stroke(cr.get());
        cairo_set_dash(cr.get(), nullptr, 0, 0.0);
        cairo_set_source_rgb(cr.get(), 0.1, 0.1, 0.1);
        cairo_move_to(cr.get(), c.width + 34.0, ly);
        cairo_show_text(cr.get(), trace.tracks[k].tag.c_str());
      }
    }
    cairo_set_dash(cr.get(), nullptr, 0, 0.0);
    if (n > 40) {
      cairo_set_source_rgb(cr.get(), 0.1, 0.1, 0.1);
      cairo_move_to(cr.get(), c.width + 10.0, c.border + 16.0 * 40.0);
      cairo_show_text(cr.get(), ("... and " + std::to_string(n - 40) + " more").c_str());
    }
    DrawScaleBar(cr.get(), c);
    DrawCaption(cr.get(), c, layout.plant_name + ": product paths (" + std::to_string(n) + " tags)");
    cairo_surface_finish(surface.get());
    if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
      return MakeError(ErrorCode::kInternal, "spaghetti: SVG encoding failed");
    }
  }
  return svg;
}

}  // namespace plantshadow
