#include "pm/vision/colour_lut.hpp"

#include <zlib.h>

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>

#include <opencv2/imgproc.hpp>

#include "pm/io/error.hpp"

namespace pm::vision {
namespace {

constexpr char kMagic[8] = {'P', 'M', 'C', 'O', 'L', 'L', 'U', 'T'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint32_t kColourSpaceBgr8 = 1;
constexpr std::size_t kHeaderBytes = 40;

void putU32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
void putU64(std::vector<std::uint8_t>& out, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) out.push_back(std::uint8_t(v >> (8 * i)));
}
std::uint32_t getU32(const std::uint8_t* p) {
  return std::uint32_t(p[0]) | std::uint32_t(p[1]) << 8 | std::uint32_t(p[2]) << 16 |
         std::uint32_t(p[3]) << 24;
}
std::uint64_t getU64(const std::uint8_t* p) {
  return std::uint64_t(getU32(p)) | std::uint64_t(getU32(p + 4)) << 32;
}
std::uint32_t crcOf(const std::uint8_t* data, std::size_t n) {
  uLong crc = crc32(0L, Z_NULL, 0);
  while (n > 0) {  // zlib takes uInt lengths
    const uInt chunk = uInt(std::min<std::size_t>(n, 1u << 30));
    crc = crc32(crc, data, chunk);
    data += chunk;
    n -= chunk;
  }
  return std::uint32_t(crc);
}
void checkBits(int bits) {
  if (bits < 4 || bits > 8) {
    throw std::invalid_argument("colour LUT: bits_per_channel must be in [4, 8], got " +
                                std::to_string(bits));
  }
}
std::string typeName(const cv::Mat& m) { return cv::typeToString(m.type()); }

}  // namespace

const char* toString(ColourClass c) {
  switch (c) {
    case ColourClass::kUnknown: return "unknown";
    case ColourClass::kGreen: return "green";
    case ColourClass::kWhite: return "white";
    case ColourClass::kOrange: return "orange";
    case ColourClass::kBlack: return "black";
  }
  return "invalid";
}

ColourClass classFromName(const std::string& name) {
  for (int c = 0; c < kClassCount; ++c) {
    if (name == toString(ColourClass(c))) return ColourClass(c);
  }
  throw std::invalid_argument("unknown colour class '" + name +
                              "' (known: unknown, green, white, orange, black)");
}

bool HsvBox::contains(int h, int s, int v) const {
  const bool h_in = h_min <= h_max ? (h >= h_min && h <= h_max) : (h >= h_min || h <= h_max);
  return h_in && s >= s_min && s <= s_max && v >= v_min && v <= v_max;
}

ColourClass classifyHsv(const std::vector<ClassBox>& boxes, int h, int s, int v) {
  for (const ClassBox& b : boxes) {
    if (b.box.contains(h, s, v)) return b.colour;
  }
  return ColourClass::kUnknown;
}

ColourLut::ColourLut(int bits_per_channel) : bits_(bits_per_channel) {
  checkBits(bits_per_channel);
  table_.assign(std::size_t(1) << (3 * bits_), std::uint8_t(ColourClass::kUnknown));
}

cv::Vec3b ColourLut::cellCentre(std::size_t index) const {
  const int s = 8 - bits_;
  const std::size_t mask = (std::size_t(1) << bits_) - 1;
  const int half = s > 0 ? 1 << (s - 1) : 0;
  const int b = int((index >> (2 * bits_)) & mask), g = int((index >> bits_) & mask),
            r = int(index & mask);
  return {std::uint8_t((b << s) + half), std::uint8_t((g << s) + half),
          std::uint8_t((r << s) + half)};
}

ColourLut ColourLut::fromHsvBoxes(const std::vector<ClassBox>& boxes, int bits_per_channel) {
  ColourLut lut(bits_per_channel);
  // Every cell centre in one image, converted once (build time, not run time).
  cv::Mat centres(1, int(lut.size()), CV_8UC3);
  auto* c = centres.ptr<cv::Vec3b>();
  for (std::size_t i = 0; i < lut.size(); ++i) c[i] = lut.cellCentre(i);
  cv::Mat hsv;
  cv::cvtColor(centres, hsv, cv::COLOR_BGR2HSV);
  const auto* h = hsv.ptr<cv::Vec3b>();
  for (std::size_t i = 0; i < lut.size(); ++i) {
    lut.table_[i] = std::uint8_t(classifyHsv(boxes, h[i][0], h[i][1], h[i][2]));
  }
  return lut;
}

ColourLut ColourLut::fromSamples(const std::vector<LabelledSample>& samples, int bits_per_channel,
                                 int min_votes, const std::vector<ClassBox>& fill_from_boxes) {
  ColourLut lut = fill_from_boxes.empty() ? ColourLut(bits_per_channel)
                                          : fromHsvBoxes(fill_from_boxes, bits_per_channel);
  std::vector<std::array<std::uint32_t, kClassCount>> votes(lut.size(),
                                                            std::array<std::uint32_t, kClassCount>{});
  for (std::size_t k = 0; k < samples.size(); ++k) {
    const LabelledSample& s = samples[k];
    const std::string which = "labelled sample " + std::to_string(k);
    if (s.image.empty() || s.image.type() != CV_8UC3) {
      throw std::invalid_argument(which + ": image must be 8-bit BGR (CV_8UC3), got " +
                                  typeName(s.image));
    }
    if (s.labels.type() != CV_8UC1 || s.labels.size() != s.image.size()) {
      throw std::invalid_argument(which + ": label mask must be CV_8UC1 of the image's size " +
                                  std::to_string(s.image.cols) + "x" + std::to_string(s.image.rows));
    }
    for (int y = 0; y < s.image.rows; ++y) {
      const auto* px = s.image.ptr<cv::Vec3b>(y);
      const auto* lb = s.labels.ptr<std::uint8_t>(y);
      for (int x = 0; x < s.image.cols; ++x) {
        if (lb[x] == kNotLabelled) continue;
        if (lb[x] >= kClassCount) {
          throw std::invalid_argument(which + ": label " + std::to_string(lb[x]) + " at (" +
                                      std::to_string(x) + ", " + std::to_string(y) +
                                      ") is not a class (0..4, 255 = not labelled)");
        }
        ++votes[lut.index(px[x][0], px[x][1], px[x][2])][lb[x]];
      }
    }
  }
  for (std::size_t i = 0; i < lut.size(); ++i) {
    const auto& v = votes[i];
    const auto best = std::max_element(v.begin(), v.end());  // first max: lower class wins
    if (*best >= std::uint32_t(std::max(1, min_votes))) {
      lut.table_[i] = std::uint8_t(best - v.begin());
    }
  }
  return lut;
}

std::vector<std::size_t> ColourLut::histogram() const {
  std::vector<std::size_t> h(kClassCount, 0);
  for (const std::uint8_t c : table_) ++h[c < kClassCount ? c : 0];
  return h;
}

void ColourLut::segment(const cv::Mat& bgr, cv::Mat& classes) const {
  if (bgr.empty() || bgr.type() != CV_8UC3) {
    throw std::invalid_argument("segment: expected an 8-bit BGR image (CV_8UC3), got " +
                                (bgr.empty() ? std::string("an empty image") : typeName(bgr)));
  }
  classes.create(bgr.size(), CV_8UC1);
  const int s = 8 - bits_, b2 = 2 * bits_;
  const std::uint8_t* t = table_.data();
  for (int y = 0; y < bgr.rows; ++y) {
    const std::uint8_t* p = bgr.ptr<std::uint8_t>(y);
    std::uint8_t* o = classes.ptr<std::uint8_t>(y);
    for (int x = 0; x < bgr.cols; ++x, p += 3) {
      o[x] = t[(unsigned(p[0] >> s) << b2) | (unsigned(p[1] >> s) << bits_) | unsigned(p[2] >> s)];
    }
  }
}

std::vector<std::uint8_t> ColourLut::serialize() const {
  std::vector<std::uint8_t> out(kMagic, kMagic + 8);
  putU32(out, kVersion);
  putU32(out, kColourSpaceBgr8);
  putU32(out, std::uint32_t(bits_));
  putU32(out, std::uint32_t(kClassCount));
  putU64(out, table_.size());
  putU32(out, crcOf(table_.data(), table_.size()));
  putU32(out, 0);  // reserved
  out.insert(out.end(), table_.begin(), table_.end());
  return out;
}

ColourLut ColourLut::deserialize(const std::vector<std::uint8_t>& bytes, const std::string& name) {
  auto fail = [&](std::size_t byte, const std::string& msg) -> void {
    throw pm::io::InputError(name, "byte " + std::to_string(byte), msg);
  };
  if (bytes.size() < kHeaderBytes) {
    fail(bytes.size(), "truncated colour LUT: " + std::to_string(bytes.size()) +
                           " bytes, the header alone is " + std::to_string(kHeaderBytes));
  }
  if (std::memcmp(bytes.data(), kMagic, 8) != 0) fail(0, "not a colour LUT (magic 'PMCOLLUT' expected)");
  const std::uint8_t* p = bytes.data();
  const std::uint32_t version = getU32(p + 8), space = getU32(p + 12), bits = getU32(p + 16),
                      classes = getU32(p + 20);
  const std::uint64_t entries = getU64(p + 24);
  const std::uint32_t crc = getU32(p + 32);
  if (version != kVersion) {
    fail(8, "unsupported LUT version " + std::to_string(version) + " (this build reads 1)");
  }
  if (space != kColourSpaceBgr8) {
    fail(12, "unsupported colour space " + std::to_string(space) + " (1 = 8-bit BGR expected)");
  }
  if (bits < 4 || bits > 8) fail(16, "bits per channel " + std::to_string(bits) + " not in [4, 8]");
  if (classes != std::uint32_t(kClassCount)) {
    fail(20, "class count " + std::to_string(classes) + ", expected " + std::to_string(kClassCount));
  }
  const std::uint64_t expected = std::uint64_t(1) << (3 * bits);
  if (entries != expected) {
    fail(24, "entry count " + std::to_string(entries) + ", expected " + std::to_string(expected) +
                 " for " + std::to_string(bits) + " bits per channel");
  }
  if (bytes.size() != kHeaderBytes + entries) {
    fail(bytes.size(), std::string(bytes.size() < kHeaderBytes + entries ? "truncated" : "trailing bytes in") +
                           " colour LUT: " + std::to_string(bytes.size()) + " bytes, expected " +
                           std::to_string(kHeaderBytes + entries));
  }
  const std::uint8_t* table = p + kHeaderBytes;
  const std::uint32_t actual = crcOf(table, std::size_t(entries));
  if (actual != crc) {
    char buf[96];
    std::snprintf(buf, sizeof buf, "checksum mismatch: header says crc32 %08x, table has %08x", crc,
                  actual);
    fail(32, buf);
  }
  ColourLut lut(static_cast<int>(bits));
  for (std::size_t i = 0; i < entries; ++i) {
    if (table[i] >= kClassCount) {
      fail(kHeaderBytes + i, "class value " + std::to_string(table[i]) + " not in 0..4");
    }
  }
  std::memcpy(lut.table_.data(), table, std::size_t(entries));
  return lut;
}

}  // namespace pm::vision
