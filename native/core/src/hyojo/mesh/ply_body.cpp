// PLY body validation ahead of OpenMesh (see ply_body.hpp).
#include "hyojo/mesh/ply_body.hpp"

#include <charconv>
#include <cstdint>
#include <cstring>
#include <vector>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

// The words of one ASCII line, as views into it.
void split_words(const std::string& line, std::vector<std::pair<const char*, const char*>>& words) {
  words.clear();
  const char* p = line.data();
  const char* end = p + line.size();
  while (p < end) {
    while (p < end && is_space(*p)) ++p;
    const char* begin = p;
    while (p < end && !is_space(*p)) ++p;
    if (p > begin) words.emplace_back(begin, p);
  }
}

// A number as OpenMesh's stream extraction reads one (an optional '+' included).
bool parse_integer(const char* begin, const char* end, long long& value) {
  if (begin < end && *begin == '+') ++begin;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  return ec == std::errc() && stop == end;
}
bool is_number(const char* begin, const char* end, bool integral) {
  if (integral) {
    long long value;
    return parse_integer(begin, end, value);
  }
  if (begin < end && *begin == '+') ++begin;
  double value;
  const auto [stop, ec] = std::from_chars(begin, end, value);
  // Out of range (1e999) is still a number; check_finite names the vertex later.
  return (ec == std::errc() || ec == std::errc::result_out_of_range) && stop == end;
}

std::string row_place(const PlyElement& element, long long row) {
  return "element '" + element.name + "' row " + std::to_string(row + 1);
}

void check_ascii_body(std::istream& in, const PlyHeader& header, const std::string& what) {
  std::string line;
  std::vector<std::pair<const char*, const char*>> words;
  // Lines are counted from the file's start, as a text editor shows them.
  long long line_no = header.header_lines, rows_read = 0;
  for (const PlyElement& element : header.elements) {
    for (long long row = 0; row < element.count; ++row) {
      do {
        if (!std::getline(in, line))
          throw Error(what + ": truncated PLY file (the header declares " + std::to_string(header.vertices) +
                      " vertices and " + std::to_string(header.faces) + " faces, " + std::to_string(header.rows) +
                      " lines, but " + std::to_string(rows_read) + " follow it)");
        ++line_no;
        split_words(line, words);
      } while (words.empty());
      ++rows_read;
      auto fail = [&](const std::string& why) {
        throw Error(what + ": damaged PLY body (line " + std::to_string(line_no) + ", " +
                    row_place(element, row) + ": " + why + ")");
      };
      size_t w = 0;
      for (const PlyProperty& property : element.properties) {
        long long values = 1;
        if (property.list) {
          if (w == words.size()) fail("the line ends before list '" + property.name + "'");
          if (!parse_integer(words[w].first, words[w].second, values) || values < 0)
            fail("list '" + property.name + "' has count '" + std::string(words[w].first, words[w].second) +
                 "', not a whole number from 0 up");
          ++w;
          if (values > static_cast<long long>(words.size() - w))
            fail("list '" + property.name + "' claims " + std::to_string(values) + " values but the line holds " +
                 std::to_string(words.size() - w));
        } else if (w == words.size()) {
          fail("the line ends before property '" + property.name + "'");
        }
        for (long long k = 0; k < values; ++k, ++w)
          if (!is_number(words[w].first, words[w].second, property.integral))
            fail("'" + std::string(words[w].first, words[w].second) + "' is not " +
                 (property.integral ? "an integer" : "a number") + " (property '" + property.name + "')");
      }
      if (w != words.size())
        fail(std::to_string(words.size()) + " values where the header declares " + std::to_string(w) +
             " (one row per line)");
    }
  }
}

// A binary body read forward through a buffer, to skip rows without a read per value.
class ByteCursor {
 public:
  explicit ByteCursor(std::istream& in) : in_(in) {}
  // False when fewer than `n` bytes are left.
  bool skip(uint64_t n) {
    while (n > 0) {
      if (!fill()) return false;
      const uint64_t take = std::min<uint64_t>(n, buffer_.size() - pos_);
      pos_ += take;
      n -= take;
    }
    return true;
  }
  bool read(void* out, size_t n) {
    auto* bytes = static_cast<unsigned char*>(out);
    while (n > 0) {
      if (!fill()) return false;
      const size_t take = std::min(n, buffer_.size() - pos_);
      std::memcpy(bytes, buffer_.data() + pos_, take);
      pos_ += take;
      bytes += take;
      n -= take;
    }
    return true;
  }
 private:
  bool fill() {
    if (pos_ < buffer_.size()) return true;
    buffer_.resize(1 << 16);
    in_.read(reinterpret_cast<char*>(buffer_.data()), static_cast<std::streamsize>(buffer_.size()));
    buffer_.resize(static_cast<size_t>(in_.gcount()));
    pos_ = 0;
    return !buffer_.empty();
  }
  std::istream& in_;
  std::vector<unsigned char> buffer_;
  size_t pos_ = 0;
};

long long decode_count(const unsigned char* bytes, int size, bool is_signed, bool big_endian) {
  uint64_t raw = 0;
  for (int i = 0; i < size; ++i) raw |= static_cast<uint64_t>(bytes[big_endian ? size - 1 - i : i]) << (8 * i);
  if (is_signed && size < 8 && (raw >> (8 * size - 1)) & 1) return static_cast<long long>(raw) - (1LL << (8 * size));
  return static_cast<long long>(raw);
}

void check_binary_body(std::istream& in, const PlyHeader& header, const std::string& what) {
  const bool big_endian = header.format == "binary_big_endian";
  ByteCursor cursor(in);
  auto cut = [&](const PlyElement& element, long long row) {
    throw Error(what + ": truncated PLY file (" + row_place(element, row) + " runs past the end of the file)");
  };
  for (const PlyElement& element : header.elements) {
    bool has_list = false;
    uint64_t row_bytes = 0;
    for (const PlyProperty& property : element.properties) {
      has_list = has_list || property.list;
      row_bytes += property.bytes;
    }
    // The header check made sure fixed-size rows fit the file; only list rows need walking.
    if (!has_list) {
      if (!cursor.skip(row_bytes * static_cast<uint64_t>(element.count))) cut(element, element.count - 1);
      continue;
    }
    for (long long row = 0; row < element.count; ++row) {
      for (const PlyProperty& property : element.properties) {
        if (!property.list) {
          if (!cursor.skip(property.bytes)) cut(element, row);
          continue;
        }
        unsigned char count_bytes[8];
        if (!cursor.read(count_bytes, property.count_bytes)) cut(element, row);
        const long long values = decode_count(count_bytes, property.count_bytes, property.count_signed, big_endian);
        auto fail = [&](const std::string& why) {
          throw Error(what + ": damaged PLY body (" + row_place(element, row) + ": list '" + property.name + "' " +
                      why + ")");
        };
        if (values < 0) fail("has a negative count, " + std::to_string(values));
        if (!cursor.skip(static_cast<uint64_t>(values) * property.bytes))
          fail("claims " + std::to_string(values) + " values, more than the rest of the file holds");
      }
    }
  }
}

}  // namespace

void check_ply_body(std::istream& body, const PlyHeader& header, const std::string& what) {
  if (header.format == "ascii") check_ascii_body(body, header, what);
  else check_binary_body(body, header, what);
}

}  // namespace hyojo
