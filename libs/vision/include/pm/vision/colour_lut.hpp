#pragma once
// The colour look-up table: every quantised BGR colour of the camera (2^bits levels per
// channel, 64^3 or 128^3 cells) holds a colour class, so segmenting an image is one
// table read per pixel (no colour-space conversion at run time). Built from HSV boxes
// per class or from labelled samples (image + label mask); serialised to the documented
// byte layout of docs/msl.md ("The LUT file"). No file I/O: callers read/write the bytes.

#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

namespace pm::vision {

// Values as stored in the table and in class images (CV_8UC1).
enum class ColourClass : std::uint8_t {
  kUnknown = 0,
  kGreen = 1,   // field carpet
  kWhite = 2,   // field lines
  kOrange = 3,  // ball
  kBlack = 4,   // obstacles (robots)
};
constexpr int kClassCount = 5;
const char* toString(ColourClass c);  // "unknown", "green", "white", "orange", "black"
// Throws std::invalid_argument for a name not in the list above.
ColourClass classFromName(const std::string& name);

// A box in OpenCV's 8-bit HSV (H 0..179, S and V 0..255), bounds inclusive. h_min > h_max
// wraps through red (e.g. 170..10).
struct HsvBox {
  int h_min = 0, h_max = 179;
  int s_min = 0, s_max = 255;
  int v_min = 0, v_max = 255;
  bool contains(int h, int s, int v) const;
};

struct ClassBox {
  ColourClass colour = ColourClass::kUnknown;
  HsvBox box;
};

// The HSV boxes a table is built from ([lut] section): the first box that contains a
// colour decides its class; a colour in no box is unknown.
ColourClass classifyHsv(const std::vector<ClassBox>& boxes, int h, int s, int v);

// One labelled sample: a BGR image (CV_8UC3) and a mask of the same size (CV_8UC1)
// holding ColourClass values; 255 = not labelled.
struct LabelledSample {
  cv::Mat image;
  cv::Mat labels;
};
constexpr std::uint8_t kNotLabelled = 255;

class ColourLut {
 public:
  // All cells unknown. bits_per_channel in [4, 8]; 6 (64^3) and 7 (128^3) are usual.
  explicit ColourLut(int bits_per_channel = 6);

  static ColourLut fromHsvBoxes(const std::vector<ClassBox>& boxes, int bits_per_channel);
  // Each cell takes the class most samples in it have (at least min_votes of them; ties
  // go to the lower class value); cells without enough samples stay unknown, or, with
  // fill_from_boxes non-empty, take the boxes' class. Throws std::invalid_argument for a
  // sample whose image or mask has the wrong type or size, or a label > kBlack.
  static ColourLut fromSamples(const std::vector<LabelledSample>& samples, int bits_per_channel,
                               int min_votes = 1, const std::vector<ClassBox>& fill_from_boxes = {});

  int bits() const { return bits_; }
  std::size_t size() const { return table_.size(); }
  const std::vector<std::uint8_t>& table() const { return table_; }
  std::size_t index(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    const int s = 8 - bits_;
    return (std::size_t(b >> s) << (2 * bits_)) | (std::size_t(g >> s) << bits_) | std::size_t(r >> s);
  }
  ColourClass classify(std::uint8_t b, std::uint8_t g, std::uint8_t r) const {
    return ColourClass(table_[index(b, g, r)]);
  }
  void set(std::size_t index, ColourClass c) { table_.at(index) = std::uint8_t(c); }
  // The BGR colour at the centre of a cell.
  cv::Vec3b cellCentre(std::size_t index) const;
  // Cells per class, indexed by ColourClass value.
  std::vector<std::size_t> histogram() const;

  // One pass: CV_8UC3 BGR image -> CV_8UC1 class image of the same size. Throws
  // std::invalid_argument naming the type it got for any other image type, or an empty image.
  void segment(const cv::Mat& bgr, cv::Mat& classes) const;

  // The file bytes of docs/msl.md (header, version, size, crc32 of the table).
  std::vector<std::uint8_t> serialize() const;
  // Throws pm::io::InputError naming `name`, the byte offset and what was expected for a
  // short or long file, a bad magic or version, a wrong checksum or a class value > 4.
  static ColourLut deserialize(const std::vector<std::uint8_t>& bytes, const std::string& name);

 private:
  int bits_;
  std::vector<std::uint8_t> table_;
};

}  // namespace pm::vision
