// PCD and PLY reading and writing. A reader of our own rather than PCL's: PCL's PCDReader
// crashes (SIGSEGV) on some malformed files, and a perception node must survive those with a
// message that names the file and the problem.
#include "lidar_completion/core/io.h"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <sstream>
#include <vector>

#include <unistd.h>

#include "lidar_completion/core/parse_number.h"

namespace lidar_completion {

std::string lowerExtension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

namespace {

std::string readWholeFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw PointCloudIoError(path + ": no such file");
  if (std::filesystem::is_directory(path, ec)) {
    throw PointCloudIoError(path + ": is a directory, expected a .pcd or .ply file");
  }
  // A FIFO, a device (a link to /dev/zero) or a socket would block or never end.
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw PointCloudIoError(path + ": not a regular file (a device, FIFO or socket is not read)");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw PointCloudIoError(path + ": cannot open for reading (permissions?)");
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (bytes.empty())
    throw PointCloudIoError(path + ": file is empty");
  return bytes;
}

/// a * b, or a PointCloudIoError naming the file when the product of header counts overflows.
std::uint64_t checkedProduct(std::uint64_t a, std::uint64_t b, const std::string& path,
                             const char* what) {
  std::uint64_t product = 0;
  if (__builtin_mul_overflow(a, b, &product)) {
    throw PointCloudIoError(path + ": malformed header: " + what + " overflows (" +
                            std::to_string(a) + " x " + std::to_string(b) + ")");
  }
  return product;
}

/// Refuses a header that claims more points than the file can hold, before anything is allocated.
void requirePointsFit(std::uint64_t points, std::uint64_t bytes_per_point, std::uint64_t available,
                      const std::string& path, const std::string& kind) {
  if (bytes_per_point == 0 || points > available / bytes_per_point) {
    throw PointCloudIoError(
        path + ": truncated " + kind + " data (the header claims " + std::to_string(points) +
        " points; " + std::to_string(available) + " bytes of data hold at most " +
        std::to_string(bytes_per_point ? available / bytes_per_point : 0) + ")");
  }
}

/// Reads header lines one at a time, keeping the byte offset of the data that follows.
class HeaderReader {
 public:
  HeaderReader(const std::string& bytes, const std::string& path) : bytes_(bytes), path_(path) {}
  bool next(std::string& line) {
    if (pos_ >= bytes_.size())
      return false;
    const std::size_t end = bytes_.find('\n', pos_);
    const std::size_t stop = end == std::string::npos ? bytes_.size() : end;
    line = bytes_.substr(pos_, stop - pos_);
    if (!line.empty() && line.back() == '\r')
      line.pop_back();
    pos_ = end == std::string::npos ? bytes_.size() : end + 1;
    ++line_;
    return true;
  }
  std::size_t offset() const { return pos_; }
  int line() const { return line_; }
  [[noreturn]] void fail(const std::string& what) const {
    throw PointCloudIoError(path_ + ":" + std::to_string(line_) + ": " + what);
  }

 private:
  const std::string& bytes_;
  const std::string& path_;
  std::size_t pos_ = 0;
  int line_ = 0;
};

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;)
    words.push_back(w);
  return words;
}

bool parseUnsigned(const std::string& text, std::uint64_t& value) {
  if (text.empty() || text.find_first_not_of("0123456789") != std::string::npos)
    return false;
  if (text.size() > 18)
    return false;
  value = std::stoull(text);
  return true;
}

double readFloat(const char* p, std::size_t size) {
  if (size == 4) {
    float v;
    std::memcpy(&v, p, 4);
    return v;
  }
  double v;
  std::memcpy(&v, p, 8);
  return v;
}

/// LZF decompression (the format of PCD's binary_compressed). Returns false on corrupt input.
bool lzfDecompress(const std::uint8_t* in, std::size_t in_size, std::uint8_t* out,
                   std::size_t out_size) {
  const std::uint8_t* ip = in;
  const std::uint8_t* const in_end = in + in_size;
  std::uint8_t* op = out;
  std::uint8_t* const out_end = out + out_size;
  while (ip < in_end) {
    std::size_t ctrl = *ip++;
    if (ctrl < 32) {  // a literal run of ctrl + 1 bytes
      ++ctrl;
      if (op + ctrl > out_end || ip + ctrl > in_end)
        return false;
      std::memcpy(op, ip, ctrl);
      op += ctrl;
      ip += ctrl;
    } else {  // a back reference
      std::size_t len = ctrl >> 5;
      if (ip >= in_end)
        return false;
      if (len == 7) {
        len += *ip++;
        if (ip >= in_end)
          return false;
      }
      const std::size_t back = ((ctrl & 0x1f) << 8) + *ip++ + 1;
      len += 2;
      if (back > static_cast<std::size_t>(op - out) || op + len > out_end)
        return false;
      const std::uint8_t* ref = op - back;
      for (std::size_t i = 0; i < len; ++i)
        *op++ = *ref++;  // may overlap: byte by byte
    }
  }
  return op == out_end;
}

/// Reads an ascii coordinate; a word that is not entirely a number fails at its line.
double parseCoordinate(const std::string& word, const HeaderReader& at) {
  const std::optional<double> v = parseWholeNumber(word);
  if (!v)
    at.fail("'" + word + "' is not a number");
  return *v;
}

/// A PCD header: the fields of a point record, the point count and the kind of data.
struct PcdLayout {
  std::vector<std::string> fields, types;
  std::vector<std::uint64_t> sizes, counts;
  std::uint64_t width = 0, height = 1, points = 0;
  bool have_width = false, have_points = false;
  std::string data_kind;
  std::vector<std::size_t> offsets;  ///< of each field within a record
  std::size_t point_step = 0;        ///< bytes per record
  int xyz[3] = {-1, -1, -1};         ///< the fields of x, y and z
};

/// The header lines up to DATA, as written (the reader stops at the first data byte).
PcdLayout readPcdHeaderLines(HeaderReader& header) {
  PcdLayout l;
  std::string line;
  while (header.next(line)) {
    const auto words = splitWords(line);
    if (words.empty() || words[0][0] == '#')
      continue;
    const std::string& key = words[0];
    auto numbers = [&](std::vector<std::uint64_t>& out) {
      out.clear();
      for (std::size_t i = 1; i < words.size(); ++i) {
        std::uint64_t v;
        if (!parseUnsigned(words[i], v))
          header.fail(key + ": '" + words[i] + "' is not a count");
        out.push_back(v);
      }
    };
    auto single = [&](std::uint64_t& out) {
      if (words.size() != 2 || !parseUnsigned(words[1], out))
        header.fail(key + " needs one count");
    };
    if (key == "VERSION" || key == "VIEWPOINT") {
      continue;
    } else if (key == "FIELDS" || key == "COLUMNS") {
      l.fields.assign(words.begin() + 1, words.end());
    } else if (key == "SIZE") {
      numbers(l.sizes);
    } else if (key == "TYPE") {
      l.types.assign(words.begin() + 1, words.end());
    } else if (key == "COUNT") {
      numbers(l.counts);
    } else if (key == "WIDTH") {
      single(l.width);
      l.have_width = true;
    } else if (key == "HEIGHT") {
      single(l.height);
    } else if (key == "POINTS") {
      single(l.points);
      l.have_points = true;
    } else if (key == "DATA") {
      if (words.size() != 2)
        header.fail("DATA needs one of ascii, binary, binary_compressed");
      l.data_kind = words[1];
      break;
    } else {
      header.fail("unknown PCD header key '" + key + "' (is this a PCD file?)");
    }
  }
  return l;
}

/// The header's lists agree in length and its point counts with each other.
void checkPcdCounts(PcdLayout& l, const std::string& path) {
  if (l.data_kind.empty())
    throw PointCloudIoError(path + ": malformed PCD header: no DATA line");
  if (l.fields.empty())
    throw PointCloudIoError(path + ": malformed PCD header: no FIELDS line");
  if (l.counts.empty())
    l.counts.assign(l.fields.size(), 1);
  if (l.sizes.size() != l.fields.size() || l.types.size() != l.fields.size() ||
      l.counts.size() != l.fields.size()) {
    throw PointCloudIoError(path +
                            ": malformed PCD header: FIELDS, SIZE, TYPE and COUNT differ "
                            "in length");
  }
  if (!l.have_points && !l.have_width) {
    throw PointCloudIoError(path + ": malformed PCD header: no POINTS or WIDTH");
  }
  if (!l.have_points)
    l.points = checkedProduct(l.width, l.height, path, "WIDTH x HEIGHT");
  if (l.have_width && checkedProduct(l.width, l.height, path, "WIDTH x HEIGHT") != l.points) {
    throw PointCloudIoError(path + ": malformed PCD header: WIDTH x HEIGHT != POINTS");
  }
}

/// Field offsets within a record, and x, y and z as FLOAT32 or FLOAT64 fields.
void layOutPcdFields(PcdLayout& l, const std::string& path) {
  l.offsets.resize(l.fields.size());
  for (std::size_t f = 0; f < l.fields.size(); ++f) {
    if (l.sizes[f] != 1 && l.sizes[f] != 2 && l.sizes[f] != 4 && l.sizes[f] != 8) {
      throw PointCloudIoError(path + ": field '" + l.fields[f] + "' has size " +
                              std::to_string(l.sizes[f]) + " (need 1, 2, 4 or 8)");
    }
    if (l.counts[f] == 0 || l.counts[f] > 1 << 16) {
      throw PointCloudIoError(path + ": field '" + l.fields[f] + "' has a bad COUNT");
    }
    l.offsets[f] = l.point_step;
    l.point_step += l.sizes[f] * l.counts[f];
    if (l.point_step > (1u << 30))
      throw PointCloudIoError(path + ": malformed PCD header: a point record over 1 GiB");
  }
  const char* axis[3] = {"x", "y", "z"};
  for (int c = 0; c < 3; ++c) {
    for (std::size_t f = 0; f < l.fields.size(); ++f) {
      if (l.fields[f] == axis[c])
        l.xyz[c] = static_cast<int>(f);
    }
    if (l.xyz[c] < 0)
      throw PointCloudIoError(path + ": no '" + axis[c] + "' field (need x, y and z)");
    const auto f = static_cast<std::size_t>(l.xyz[c]);
    if (l.types[f] != "F" || (l.sizes[f] != 4 && l.sizes[f] != 8)) {
      throw PointCloudIoError(path + ": field '" + std::string(axis[c]) +
                              "' must be FLOAT32 or FLOAT64 (PCD type F, size 4 or 8)");
    }
  }
}

/// Before the allocation: the points fit the bytes after the header (an ascii point needs at
/// least "0 0 0\n", binary data its records) and the kind of data is known.
void requirePcdDataFits(const PcdLayout& l, std::size_t available, const std::string& path) {
  if (l.data_kind == "ascii") {
    requirePointsFit(l.points, 6, available, path, "ascii");
  } else if (l.data_kind == "binary") {
    requirePointsFit(l.points, l.point_step, available, path, "binary");
  } else if (l.data_kind == "binary_compressed") {
    // An LZF back reference of 3 bytes expands to at most 264: no block expands beyond 132x.
    const std::uint64_t raw = checkedProduct(l.points, l.point_step, path, "POINTS x record size");
    if (raw / 132 > available) {
      requirePointsFit(l.points, l.point_step, 132 * static_cast<std::uint64_t>(available), path,
                       "compressed");
    }
  } else {
    // Refused here, before the allocation: no size check above applies to an unknown kind (a
    // fuzzing run found WIDTH 6e14 with DATA 'L' allocating petabytes).
    throw PointCloudIoError(path + ": unknown DATA '" + l.data_kind +
                            "' (expected ascii, binary or binary_compressed)");
  }
}

void readPcdAscii(const PcdLayout& l, HeaderReader& lines, const std::string& path,
                  PointCloud& cloud) {
  std::size_t column_of[3];
  for (int c = 0; c < 3; ++c) {
    std::size_t column = 0;
    for (std::size_t f = 0; f < static_cast<std::size_t>(l.xyz[c]); ++f)
      column += l.counts[f];
    column_of[c] = column;
  }
  const std::size_t n = cloud.size();
  std::size_t read = 0;
  std::string line;
  while (read < n && lines.next(line)) {
    const auto words = splitWords(line);
    if (words.empty())
      continue;
    for (int c = 0; c < 3; ++c) {
      if (column_of[c] >= words.size())
        lines.fail("too few values on a point line");
      cloud[read][c] = parseCoordinate(words[column_of[c]], lines);
    }
    ++read;
  }
  if (read < n) {
    throw PointCloudIoError(path + ": truncated ascii data (" + std::to_string(read) + " of " +
                            std::to_string(n) + " points)");
  }
}

void readPcdBinary(const PcdLayout& l, const std::string& bytes, std::size_t data_start,
                   const std::string& path, PointCloud& cloud) {
  const std::size_t n = cloud.size();
  const std::size_t need = n * l.point_step;
  if (bytes.size() - data_start < need) {
    throw PointCloudIoError(path + ": truncated binary data (" +
                            std::to_string(bytes.size() - data_start) + " of " +
                            std::to_string(need) + " bytes)");
  }
  const char* base = bytes.data() + data_start;
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const auto f = static_cast<std::size_t>(l.xyz[c]);
      cloud[i][c] = readFloat(base + i * l.point_step + l.offsets[f], l.sizes[f]);
    }
  }
}

void readPcdCompressed(const PcdLayout& l, const std::string& bytes, std::size_t data_start,
                       const std::string& path, PointCloud& cloud) {
  const std::size_t n = cloud.size();
  if (bytes.size() - data_start < 8)
    throw PointCloudIoError(path + ": truncated compressed data");
  std::uint32_t compressed = 0, uncompressed = 0;
  std::memcpy(&compressed, bytes.data() + data_start, 4);
  std::memcpy(&uncompressed, bytes.data() + data_start + 4, 4);
  if (uncompressed != n * l.point_step) {
    throw PointCloudIoError(path + ": compressed block holds " + std::to_string(uncompressed) +
                            " bytes, the header implies " + std::to_string(n * l.point_step));
  }
  if (bytes.size() - data_start - 8 < compressed) {
    throw PointCloudIoError(path + ": truncated compressed data (" +
                            std::to_string(bytes.size() - data_start - 8) + " of " +
                            std::to_string(compressed) + " bytes)");
  }
  std::vector<std::uint8_t> plain(uncompressed);
  if (n > 0 && !lzfDecompress(reinterpret_cast<const std::uint8_t*>(bytes.data() + data_start + 8),
                              compressed, plain.data(), plain.size())) {
    throw PointCloudIoError(path + ": corrupt compressed data (LZF)");
  }
  // binary_compressed stores fields one after another (all x, then all y, ...).
  for (int c = 0; c < 3; ++c) {
    const auto f = static_cast<std::size_t>(l.xyz[c]);
    const std::size_t field_start = l.offsets[f] * n;
    const std::size_t stride = l.sizes[f] * l.counts[f];
    for (std::size_t i = 0; i < n; ++i) {
      cloud[i][c] = readFloat(
          reinterpret_cast<const char*>(plain.data()) + field_start + i * stride, l.sizes[f]);
    }
  }
}

PointCloud readPcd(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  HeaderReader header(bytes, path);
  PcdLayout layout = readPcdHeaderLines(header);
  checkPcdCounts(layout, path);
  layOutPcdFields(layout, path);
  const std::size_t data_start = header.offset();
  requirePcdDataFits(layout, bytes.size() - data_start, path);
  PointCloud cloud(static_cast<std::size_t>(layout.points));
  if (layout.data_kind == "ascii")
    readPcdAscii(layout, header, path, cloud);
  else if (layout.data_kind == "binary")
    readPcdBinary(layout, bytes, data_start, path, cloud);
  else
    readPcdCompressed(layout, bytes, data_start, path, cloud);
  return cloud;
}

std::size_t plyTypeSize(const std::string& type) {
  static const std::pair<const char*, std::size_t> table[] = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  for (const auto& [name, size] : table) {
    if (type == name)
      return size;
  }
  return 0;
}

bool plyIsFloat(const std::string& type) {
  return type == "float" || type == "float32" || type == "double" || type == "float64";
}

struct PlyProperty {
  std::string name, type;
  bool list = false;
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::vector<PlyProperty> properties;
  /// Bytes of one binary record (list properties have no fixed size and count 0).
  std::size_t recordSize() const {
    std::size_t size = 0;
    for (const auto& p : properties)
      size += plyTypeSize(p.type);
    return size;
  }
};

/// A PLY header: its format and elements, and where x, y and z are among the vertex properties.
struct PlyLayout {
  std::string format;
  std::vector<PlyElement> elements;
  std::size_t vertex_element = 0;  ///< index in elements
  int xyz[3] = {-1, -1, -1};       ///< vertex properties of x, y and z
  const PlyElement& vertex() const { return elements[vertex_element]; }
};

/// The header lines up to end_header, as written (the reader stops at the first data byte).
PlyLayout readPlyHeaderLines(HeaderReader& header, const std::string& path) {
  std::string line;
  if (!header.next(line) || line != "ply") {
    throw PointCloudIoError(path + ": not a PLY file (first line is not 'ply')");
  }
  PlyLayout l;
  bool ended = false;
  while (header.next(line)) {
    const auto words = splitWords(line);
    if (words.empty())
      continue;
    if (words[0] == "comment" || words[0] == "obj_info")
      continue;
    if (words[0] == "format") {
      if (words.size() < 2)
        header.fail("format needs a kind");
      l.format = words[1];
    } else if (words[0] == "element") {
      std::uint64_t count;
      if (words.size() != 3 || !parseUnsigned(words[2], count))
        header.fail("bad element line");
      l.elements.push_back({words[1], count, {}});
    } else if (words[0] == "property") {
      if (l.elements.empty())
        header.fail("property before any element");
      if (words.size() == 5 && words[1] == "list") {
        l.elements.back().properties.push_back({words[4], words[3], true});
      } else if (words.size() == 3) {
        if (plyTypeSize(words[1]) == 0)
          header.fail("unknown property type '" + words[1] + "'");
        l.elements.back().properties.push_back({words[2], words[1], false});
      } else {
        header.fail("bad property line");
      }
    } else if (words[0] == "end_header") {
      ended = true;
      break;
    } else {
      header.fail("unknown PLY header keyword '" + words[0] + "'");
    }
  }
  if (!ended)
    throw PointCloudIoError(path + ": malformed PLY header: no end_header");
  return l;
}

/// A supported format, the vertex element, and x, y and z as float or double properties.
void locatePlyVertices(PlyLayout& l, const std::string& path) {
  if (l.format != "ascii" && l.format != "binary_little_endian") {
    throw PointCloudIoError(path + ": PLY format '" + l.format +
                            "' is not supported (ascii or binary_little_endian)");
  }
  l.vertex_element = l.elements.size();
  for (std::size_t e = 0; e < l.elements.size(); ++e) {
    if (l.elements[e].name == "vertex") {
      l.vertex_element = e;
      break;
    }
  }
  if (l.vertex_element == l.elements.size())
    throw PointCloudIoError(path + ": no 'vertex' element");
  const PlyElement& vertex = l.vertex();
  const char* axis[3] = {"x", "y", "z"};
  for (std::size_t p = 0; p < vertex.properties.size(); ++p) {
    if (vertex.properties[p].list) {
      throw PointCloudIoError(path + ": list property in the vertex element is not supported");
    }
    for (int c = 0; c < 3; ++c) {
      if (vertex.properties[p].name == axis[c])
        l.xyz[c] = static_cast<int>(p);
    }
  }
  for (int c = 0; c < 3; ++c) {
    if (l.xyz[c] < 0)
      throw PointCloudIoError(path + ": no '" + axis[c] + "' property (need x, y and z)");
    if (!plyIsFloat(vertex.properties[static_cast<std::size_t>(l.xyz[c])].type)) {
      throw PointCloudIoError(path + ": property '" + std::string(axis[c]) +
                              "' must be float or double");
    }
  }
}

void readPlyAscii(const PlyLayout& l, HeaderReader& lines, const std::string& path,
                  PointCloud& cloud) {
  std::string line;
  std::uint64_t skip = 0;  // lines of the elements before the vertices
  for (std::size_t e = 0; e < l.vertex_element; ++e)
    skip += l.elements[e].count;
  for (std::uint64_t i = 0; i < skip; ++i) {
    if (!lines.next(line))
      throw PointCloudIoError(path + ": truncated PLY data");
  }
  const std::size_t n = cloud.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (!lines.next(line)) {
      throw PointCloudIoError(path + ": truncated ascii data (" + std::to_string(i) + " of " +
                              std::to_string(n) + " vertices)");
    }
    const auto words = splitWords(line);
    if (words.size() < l.vertex().properties.size())
      lines.fail("too few values on a vertex line");
    for (int c = 0; c < 3; ++c)
      cloud[i][c] = parseCoordinate(words[static_cast<std::size_t>(l.xyz[c])], lines);
  }
}

void readPlyBinary(const PlyLayout& l, const std::string& bytes, std::size_t data_start,
                   const std::string& path, PointCloud& cloud) {
  std::size_t skip = 0;  // bytes of the elements before the vertices
  for (std::size_t e = 0; e < l.vertex_element; ++e) {
    for (const auto& p : l.elements[e].properties) {
      if (p.list) {
        throw PointCloudIoError(path +
                                ": binary PLY with list properties before the vertices "
                                "is not supported");
      }
    }
  }
  for (std::size_t e = 0; e < l.vertex_element; ++e) {
    skip += checkedProduct(l.elements[e].recordSize(), l.elements[e].count, path,
                           "element size x count");
    if (skip > bytes.size())
      throw PointCloudIoError(path + ": truncated PLY data (elements before the vertices)");
  }
  const PlyElement& vertex = l.vertex();
  std::vector<std::size_t> offsets;
  std::size_t step = 0;
  for (const auto& p : vertex.properties) {
    offsets.push_back(step);
    step += plyTypeSize(p.type);
  }
  const std::size_t n = cloud.size();
  const std::size_t start = data_start + skip;
  if (bytes.size() < start || bytes.size() - start < n * step) {
    throw PointCloudIoError(path + ": truncated binary data (need " + std::to_string(n * step) +
                            " bytes of vertices)");
  }
  for (std::size_t i = 0; i < n; ++i) {
    for (int c = 0; c < 3; ++c) {
      const auto p = static_cast<std::size_t>(l.xyz[c]);
      cloud[i][c] = readFloat(bytes.data() + start + i * step + offsets[p],
                              plyTypeSize(vertex.properties[p].type));
    }
  }
}

PointCloud readPly(const std::string& path) {
  const std::string bytes = readWholeFile(path);
  HeaderReader header(bytes, path);
  PlyLayout layout = readPlyHeaderLines(header, path);
  locatePlyVertices(layout, path);
  const PlyElement& vertex = layout.vertex();
  const bool ascii = layout.format == "ascii";
  // Before the allocation: an ascii vertex needs at least "0 0 0\n", a binary one its record.
  requirePointsFit(vertex.count, ascii ? 6 : std::max<std::size_t>(1, vertex.recordSize()),
                   bytes.size() - std::min(bytes.size(), header.offset()), path,
                   ascii ? "ascii" : "binary");
  PointCloud cloud(static_cast<std::size_t>(vertex.count));
  if (ascii)
    readPlyAscii(layout, header, path, cloud);
  else
    readPlyBinary(layout, bytes, header.offset(), path, cloud);
  return cloud;
}

}  // namespace

PointCloud loadPointCloud(const std::string& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".pcd")
    return readPcd(path);
  if (ext == ".ply")
    return readPly(path);
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw PointCloudIoError(path + ": is a directory, expected a .pcd or .ply file");
  }
  throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
}

namespace {

void checkExtraField(const std::string& path, const PointCloud& cloud, const ExtraField& extra) {
  const bool name_ok =
      !extra.name.empty() && std::all_of(extra.name.begin(), extra.name.end(), [](char c) {
        return std::isalnum(static_cast<unsigned char>(c)) || c == '_';
      });
  if (!name_ok)
    throw PointCloudIoError(path + ": bad field name '" + extra.name + "'");
  if (extra.name == "x" || extra.name == "y" || extra.name == "z")
    throw PointCloudIoError(path + ": field name '" + extra.name + "' is a coordinate");
  if (extra.values.size() != cloud.size()) {
    throw PointCloudIoError(path + ": field " + extra.name + " has " +
                            std::to_string(extra.values.size()) + " values for " +
                            std::to_string(cloud.size()) + " points");
  }
}

void writeHeader(std::ostream& out, const std::string& ext, std::size_t n, bool ascii,
                 const std::vector<ExtraField>& extra) {
  std::string names, sizes, types, counts, properties;
  for (const auto& f : extra) {
    names += " " + f.name;
    sizes += " 4";
    types += " F";
    counts += " 1";
    properties += "property float " + f.name + "\n";
  }
  if (ext == ".pcd") {
    out << "# .PCD v0.7 - Point Cloud Data file format (lidar_completion)\nVERSION 0.7\n"
        << "FIELDS x y z" << names << "\nSIZE 4 4 4" << sizes << "\nTYPE F F F" << types
        << "\nCOUNT 1 1 1" << counts << "\nWIDTH " << n << "\nHEIGHT 1\n"
        << "VIEWPOINT 0 0 0 1 0 0 0\nPOINTS " << n << "\nDATA " << (ascii ? "ascii" : "binary")
        << "\n";
  } else {
    out << "ply\nformat " << (ascii ? "ascii" : "binary_little_endian") << " 1.0\n"
        << "comment lidar_completion\nelement vertex " << n << "\n"
        << "property float x\nproperty float y\nproperty float z\n"
        << properties << "end_header\n";
  }
}

}  // namespace

void savePointCloud(const std::string& path, const PointCloud& cloud, bool ascii,
                    const ExtraField* extra) {
  savePointCloud(path, cloud, extra ? std::vector<ExtraField>{*extra} : std::vector<ExtraField>{},
                 ascii);
}

void savePointCloud(const std::string& path, const PointCloud& cloud,
                    const std::vector<ExtraField>& extra, bool ascii) {
  if (cloud.empty())
    throw PointCloudIoError(path + ": refusing to write an empty cloud");
  const std::string ext = lowerExtension(path);
  if (ext != ".pcd" && ext != ".ply") {
    throw PointCloudIoError(path + ": unknown extension '" + ext + "' (expected .pcd or .ply)");
  }
  for (std::size_t k = 0; k < extra.size(); ++k) {
    checkExtraField(path, cloud, extra[k]);
    for (std::size_t j = 0; j < k; ++j) {
      if (extra[j].name == extra[k].name)
        throw PointCloudIoError(path + ": field " + extra[k].name + " given twice");
    }
  }
  std::ofstream out(path, std::ios::binary);
  if (!out)
    throw PointCloudIoError(path + ": cannot open for writing");
  writeHeader(out, ext, cloud.size(), ascii, extra);
  const std::size_t stride = 3 + extra.size();
  std::vector<float> data;
  data.reserve(stride * cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    for (int c = 0; c < 3; ++c)
      data.push_back(static_cast<float>(cloud[i][c]));
    for (const auto& f : extra)
      data.push_back(f.values[i]);
  }
  if (ascii) {
    out.precision(9);
    for (std::size_t k = 0; k < data.size(); ++k)
      out << data[k] << ((k + 1) % stride == 0 ? '\n' : ' ');
  } else {
    out.write(reinterpret_cast<const char*>(data.data()),
              static_cast<std::streamsize>(data.size() * sizeof(float)));
  }
  if (!out)
    throw PointCloudIoError(path + ": write failed (disk full?)");
}

PointCloud dropZeroPadding(const PointCloud& cloud) {
  PointCloud kept;
  kept.reserve(cloud.size());
  for (const auto& p : cloud) {
    if (!(p.x() == 0.0 && p.y() == 0.0 && p.z() == 0.0))
      kept.push_back(p);
  }
  return kept;
}

void writeFileAtomically(const std::string& path, const std::string& contents) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << contents;
    out.flush();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(tmp, ignored);
      throw std::runtime_error(path + ": cannot write (" + std::strerror(errno) + ")");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::error_code ignored;
    std::filesystem::remove(tmp, ignored);
    throw std::runtime_error(path + ": cannot replace (" + ec.message() + ")");
  }
}

}  // namespace lidar_completion
