#pragma once
// An RGB picture to draw on in pixel coordinates, returned as PNG bytes. OpenCV does the
// drawing but stays out of this header, so users of pm::plot do not see it.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace pm::plot {

struct Color {
  std::uint8_t r = 0, g = 0, b = 0;
  bool operator==(const Color& o) const { return r == o.r && g == o.g && b == o.b; }
  bool operator!=(const Color& o) const { return !(*this == o); }
};

inline constexpr Color kBlack{0, 0, 0};
inline constexpr Color kWhite{255, 255, 255};
inline constexpr Color kGrey{128, 128, 128};
inline constexpr Color kLightGrey{220, 220, 220};
inline constexpr Color kRed{220, 30, 30};
inline constexpr Color kGreen{0, 150, 0};
inline constexpr Color kBlue{20, 90, 220};
inline constexpr Color kOrange{240, 130, 0};
inline constexpr Color kMagenta{210, 0, 170};

// Continuous pixel coordinates: x to the right, y down; pixel (c, r) covers
// [c, c + 1) x [r, r + 1), so its centre is (c + 0.5, r + 0.5).
struct Pixel {
  double x = 0.0;
  double y = 0.0;
};

enum class Align { kLeft, kCenter, kRight };

class Canvas {
 public:
  Canvas(int width, int height, Color background = kWhite);
  Canvas(const Canvas& other);
  Canvas(Canvas&& other) noexcept;
  Canvas& operator=(const Canvas& other);
  Canvas& operator=(Canvas&& other) noexcept;
  ~Canvas();

  int width() const;
  int height() const;
  Color at(int col, int row) const;

  // Anti-aliased strokes; thickness in pixels. A negative thickness fills circles and
  // rectangles. Everything is clipped to the clip rectangle (the whole canvas by default).
  void line(Pixel a, Pixel b, Color color, int thickness = 1);
  void dashedLine(Pixel a, Pixel b, Color color, int thickness = 1, double dash_px = 8.0);
  void polyline(const std::vector<Pixel>& points, Color color, int thickness = 1);
  void circle(Pixel centre, double radius_px, Color color, int thickness = 1);
  void rectangle(Pixel corner, Pixel opposite, Color color, int thickness = 1);

  // Text in the Hershey simplex font; `size_px` is the height of a capital letter and
  // `anchor` the point on the baseline that `align` refers to.
  void text(const std::string& s, Pixel anchor, double size_px, Color color,
            Align align = Align::kLeft, int thickness = 1);
  // The same turned 90 degrees anticlockwise (reads bottom to top), centred on `centre`.
  void verticalText(const std::string& s, Pixel centre, double size_px, Color color,
                    int thickness = 1);
  // Width and height (capital letter to baseline) the text would take.
  Pixel textSize(const std::string& s, double size_px, int thickness = 1) const;

  // Limits drawing to [corner, opposite) until resetClip().
  void setClip(Pixel corner, Pixel opposite);
  void resetClip();

  std::string png() const;

  struct Impl;  // the OpenCV image; defined in src/canvas_impl.hpp for pm::plot itself
  Impl& impl() { return *impl_; }
  const Impl& impl() const { return *impl_; }

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace pm::plot
