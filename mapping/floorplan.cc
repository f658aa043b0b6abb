#include "mapping/floorplan.h"

#include <fmt/format.h>

#include <opencv2/imgproc.hpp>
#include <string>
#include <utility>
#include <vector>

namespace amaius {
namespace {

constexpr double kMarginM = 0.3;
constexpr double kLegendM = 1.2;  // space below the plan for the legend and scale bar

// Colours as BGR for OpenCV and as hex for SVG.
struct Colour {
  cv::Scalar bgr;
  const char* hex;
};
const Colour kOccupiedColour{{40, 40, 40}, "#282828"};
const Colour kFreeColour{{255, 255, 255}, "#ffffff"};
const Colour kUnknownColour{{200, 200, 200}, "#c8c8c8"};
const Colour kObjectColour{{200, 120, 40}, "#2878c8"};
const Colour kTurningColour{{120, 180, 120}, "#78b478"};
const Colour kHazardColour{{0, 140, 255}, "#ff8c00"};

Colour VerdictColour(Verdict verdict) {
  switch (verdict) {
    case Verdict::kPass:
      return {{60, 170, 60}, "#3caa3c"};
    case Verdict::kPinch:
      return {{0, 190, 240}, "#f0be00"};
    case Verdict::kFail:
      return {{40, 40, 220}, "#dc2828"};
  }
  return kOccupiedColour;
}

Verdict FirstVerdict(const PassageReport& p) {
  return p.verdicts.empty() ? Verdict::kFail : p.verdicts.front().verdict;
}

// Plan coordinates: x to the right, y up; the picture's rows grow downwards.
struct Frame {
  Eigen::Vector2d low, high;
  double scale;  // pixels (or SVG units) per metre
  double width() const { return (high.x() - low.x()) * scale; }
  double plan_height() const { return (high.y() - low.y()) * scale; }
  double height() const { return plan_height() + kLegendM * scale; }
  cv::Point2d At(const Eigen::Vector2d& p) const {
    return {(p.x() - low.x()) * scale, (high.y() - p.y()) * scale};
  }
};

Frame FrameOf(const OccupancyGrid& grid, double scale) {
  const Eigen::Vector2d size(grid.width() * grid.cell_m, grid.height() * grid.cell_m);
  return {grid.origin_m.array() - kMarginM, (grid.origin_m + size).array() + kMarginM, scale};
}

std::vector<std::pair<std::string, Colour>> Legend() {
  return {{"pass", VerdictColour(Verdict::kPass)}, {"pinch", VerdictColour(Verdict::kPinch)},
          {"fail", VerdictColour(Verdict::kFail)}, {"object", kObjectColour},
          {"occupied", kOccupiedColour},           {"turning space", kTurningColour}};
}

double ScaleBarM(const Frame& f) { return f.high.x() - f.low.x() > 4 ? 2.0 : 1.0; }

}  // namespace

std::string FloorplanSvg(const SurveyMap& map) {
  const OccupancyGrid& grid = map.access.grid;
  const Frame f = FrameOf(grid, 100);
  std::string svg = fmt::format(
      R"(<svg xmlns="http://www.w3.org/2000/svg" width="{:.0f}" height="{:.0f}" viewBox="0 0 {:.0f} {:.0f}" font-family="sans-serif">)"
      "\n<rect width=\"100%\" height=\"100%\" fill=\"{}\"/>\n",
      f.width(), f.height(), f.width(), f.height(), kUnknownColour.hex);
  const double cell = grid.cell_m * f.scale;
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const uint8_t s = grid.state(y, x);
      if (s == kUnknown) continue;
      const cv::Point2d p = f.At(grid.origin_m + Eigen::Vector2d(x, y + 1) * grid.cell_m);
      svg += fmt::format(R"(<rect x="{:.1f}" y="{:.1f}" width="{:.1f}" height="{:.1f}" fill="{}"/>)"
                         "\n",
                         p.x, p.y, cell + 0.3, cell + 0.3,
                         s == kOccupied ? kOccupiedColour.hex : kFreeColour.hex);
    }
  }
  for (const TurningSpace& t : map.access.turning_spaces) {
    const cv::Point2d c = f.At(t.centre_m);
    svg += fmt::format(
        R"(<circle cx="{:.1f}" cy="{:.1f}" r="{:.1f}" fill="none" stroke="{}" stroke-width="3" stroke-dasharray="8 6"/>)"
        "\n",
        c.x, c.y, 0.7625 * f.scale, kTurningColour.hex);
  }
  for (const ObjectVolume& o : map.objects().objects) {
    std::string points;
    for (const Eigen::Vector2d& corner : o.box.FootprintCorners()) {
      const cv::Point2d p = f.At(corner);
      points += fmt::format("{:.1f},{:.1f} ", p.x, p.y);
    }
    const cv::Point2d c = f.At(o.box.centre_m.head<2>());
    svg += fmt::format(
        R"(<polygon points="{}" fill="{}" fill-opacity="0.35" stroke="{}" stroke-width="2"/>)"
        "\n"
        R"(<text x="{:.1f}" y="{:.1f}" font-size="16" text-anchor="middle">{} #{}</text>)"
        "\n",
        points, kObjectColour.hex, kObjectColour.hex, c.x, c.y, o.class_name, o.id);
  }
  for (const Hazard& h : map.access.hazards) {
    for (const ObjectVolume& o : map.objects().objects) {
      if (o.id != h.object) continue;
      const cv::Point2d c = f.At(o.box.centre_m.head<2>());
      svg += fmt::format(
          R"(<text x="{:.1f}" y="{:.1f}" font-size="22" fill="{}" text-anchor="middle">! protrudes {:.2f} m</text>)"
          "\n",
          c.x, c.y + 24, kHazardColour.hex, h.protrusion_m);
    }
  }
  for (const PassageReport& p : map.access.passages) {
    const cv::Point2d a = f.At(p.from_m), b = f.At(p.to_m), n = f.At(p.narrowest_m);
    const Colour colour = VerdictColour(FirstVerdict(p));
    svg += fmt::format(
        R"(<line x1="{:.1f}" y1="{:.1f}" x2="{:.1f}" y2="{:.1f}" stroke="{}" stroke-width="6" stroke-linecap="round"/>)"
        "\n"
        R"(<text x="{:.1f}" y="{:.1f}" font-size="18" fill="{}">{}: {:.0f} mm {}</text>)"
        "\n",
        a.x, a.y, b.x, b.y, colour.hex, n.x + 8, n.y - 8, colour.hex, p.name,
        p.clear_width_m * 1000, VerdictName(FirstVerdict(p)));
  }
  // Scale bar, axes, legend.
  const double bar = ScaleBarM(f) * f.scale;
  const double y0 = f.plan_height() + 30;
  svg += fmt::format(
      R"(<rect x="20" y="{:.0f}" width="{:.0f}" height="10" fill="black"/><text x="20" y="{:.0f}" font-size="16">{:.0f} m</text>)"
      "\n",
      y0, bar, y0 + 30, ScaleBarM(f));
  svg += fmt::format(
      R"(<line x1="{0:.0f}" y1="{1:.0f}" x2="{2:.0f}" y2="{1:.0f}" stroke="black" stroke-width="3"/><text x="{3:.0f}" y="{1:.0f}" font-size="16">x</text>)"
      R"(<line x1="{0:.0f}" y1="{1:.0f}" x2="{0:.0f}" y2="{4:.0f}" stroke="black" stroke-width="3"/><text x="{0:.0f}" y="{5:.0f}" font-size="16">y</text>)"
      "\n",
      bar + 80, y0 + 60, bar + 140, bar + 145, y0 + 0, y0 - 5);
  double x = bar + 200;
  for (const auto& [label, colour] : Legend()) {
    svg += fmt::format(
        R"(<rect x="{:.0f}" y="{:.0f}" width="20" height="20" fill="{}"/><text x="{:.0f}" y="{:.0f}" font-size="16">{}</text>)"
        "\n",
        x, y0, colour.hex, x + 26, y0 + 16, label);
    x += 40 + 9 * static_cast<double>(label.size());
  }
  svg += "</svg>\n";
  return svg;
}

cv::Mat FloorplanImage(const SurveyMap& map, double pixels_per_m) {
  const OccupancyGrid& grid = map.access.grid;
  const Frame f = FrameOf(grid, pixels_per_m);
  cv::Mat image(static_cast<int>(f.height()), static_cast<int>(f.width()), CV_8UC3,
                kUnknownColour.bgr);
  const auto px = [&](const Eigen::Vector2d& p) {
    const cv::Point2d q = f.At(p);
    return cv::Point(static_cast<int>(std::lround(q.x)), static_cast<int>(std::lround(q.y)));
  };
  for (int y = 0; y < grid.height(); ++y) {
    for (int x = 0; x < grid.width(); ++x) {
      const uint8_t s = grid.state(y, x);
      if (s == kUnknown) continue;
      cv::rectangle(image, px(grid.origin_m + Eigen::Vector2d(x, y + 1) * grid.cell_m),
                    px(grid.origin_m + Eigen::Vector2d(x + 1, y) * grid.cell_m),
                    s == kOccupied ? kOccupiedColour.bgr : kFreeColour.bgr, cv::FILLED);
    }
  }
  for (const TurningSpace& t : map.access.turning_spaces) {
    cv::circle(image, px(t.centre_m), static_cast<int>(0.7625 * pixels_per_m), kTurningColour.bgr,
               2);
  }
  for (const ObjectVolume& o : map.objects().objects) {
    std::vector<cv::Point> polygon;
    for (const Eigen::Vector2d& corner : o.box.FootprintCorners()) polygon.push_back(px(corner));
    cv::polylines(image, polygon, true, kObjectColour.bgr, 2, cv::LINE_AA);
    cv::putText(image, fmt::format("{} #{}", o.class_name, o.id), px(o.box.centre_m.head<2>()),
                cv::FONT_HERSHEY_SIMPLEX, 0.45, kObjectColour.bgr, 1, cv::LINE_AA);
  }
  for (const PassageReport& p : map.access.passages) {
    const cv::Scalar colour = VerdictColour(FirstVerdict(p)).bgr;
    cv::line(image, px(p.from_m), px(p.to_m), colour, 4, cv::LINE_AA);
    cv::putText(image,
                fmt::format("{:.0f} mm {}", p.clear_width_m * 1000, VerdictName(FirstVerdict(p))),
                px(p.narrowest_m) + cv::Point(6, -6), cv::FONT_HERSHEY_SIMPLEX, 0.5, colour, 1,
                cv::LINE_AA);
  }
  const int y0 = static_cast<int>(f.plan_height()) + 30;
  const int bar = static_cast<int>(ScaleBarM(f) * pixels_per_m);
  cv::rectangle(image, {20, y0}, {20 + bar, y0 + 10}, {0, 0, 0}, cv::FILLED);
  cv::putText(image, fmt::format("{:.0f} m", ScaleBarM(f)), {20, y0 + 32}, cv::FONT_HERSHEY_SIMPLEX,
              0.5, {0, 0, 0});
  cv::arrowedLine(image, {bar + 80, y0 + 60}, {bar + 140, y0 + 60}, {0, 0, 0}, 2);
  cv::arrowedLine(image, {bar + 80, y0 + 60}, {bar + 80, y0}, {0, 0, 0}, 2);
  cv::putText(image, "x", {bar + 145, y0 + 64}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  cv::putText(image, "y", {bar + 86, y0 + 8}, cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 0, 0});
  int x = bar + 200;
  for (const auto& [label, colour] : Legend()) {
    cv::rectangle(image, {x, y0}, {x + 16, y0 + 16}, colour.bgr, cv::FILLED);
    cv::putText(image, label, {x + 20, y0 + 14}, cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0});
    x += 40 + 9 * static_cast<int>(label.size());
  }
  return image;
}

}  // namespace amaius
