// Binary record container with explicit bounds checks on every read.
#include "hyojo/model/archive.hpp"

#include <cstring>

#include "hyojo/error.hpp"

namespace hyojo {
namespace {

template <typename T>
void put(std::string& out, T value) {
  out.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

class Cursor {
 public:
  Cursor(const std::string& data, size_t begin, size_t end, const std::string& what)
      : data_(data), pos_(begin), end_(end), what_(what) {}
  template <typename T>
  T take() {
    need(sizeof(T));
    T value;
    std::memcpy(&value, data_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  std::string take_bytes(uint64_t n) {
    need(n);
    std::string s = data_.substr(pos_, n);
    pos_ += n;
    return s;
  }
  bool done() const { return pos_ >= end_; }

 private:
  void need(uint64_t n) const {
    if (n > end_ - pos_) throw Error(what_ + ": damaged model file (a record runs past the end)");
  }
  const std::string& data_;
  size_t pos_, end_;
  const std::string& what_;
};

size_t element_size(RecordType t) {
  switch (t) {
    case RecordType::F32: return 4;
    case RecordType::F64: return 8;
    case RecordType::I32: return 4;
    case RecordType::Text: return 1;
  }
  return 0;
}

}  // namespace

uint64_t fnv1a64(const char* data, size_t size) {
  uint64_t h = 1469598103934665603ull;
  for (size_t i = 0; i < size; ++i) {
    h ^= static_cast<unsigned char>(data[i]);
    h *= 1099511628211ull;
  }
  return h;
}

void ArchiveWriter::add(const std::string& name, RecordType type, std::vector<uint64_t> shape,
                        const void* data, size_t bytes) {
  put<uint16_t>(payload_, static_cast<uint16_t>(name.size()));
  payload_ += name;
  put<uint8_t>(payload_, static_cast<uint8_t>(type));
  put<uint8_t>(payload_, static_cast<uint8_t>(shape.size()));
  for (uint64_t d : shape) put<uint64_t>(payload_, d);
  put<uint64_t>(payload_, bytes);
  payload_.append(static_cast<const char*>(data), bytes);
}

void ArchiveWriter::add_text(const std::string& name, const std::string& text) {
  add(name, RecordType::Text, {text.size()}, text.data(), text.size());
}

std::string ArchiveWriter::finish(const char magic[8], uint32_t version) const {
  std::string out(magic, 8);
  put<uint32_t>(out, version);
  put<uint32_t>(out, 0);
  put<uint64_t>(out, payload_.size());
  out += payload_;
  put<uint64_t>(out, fnv1a64(payload_.data(), payload_.size()));
  return out;
}

ArchiveReader::ArchiveReader(const std::string& data, const char magic[8], uint32_t max_version,
                             const std::string& what)
    : what_(what) {
  constexpr size_t header = 8 + 4 + 4 + 8;
  if (data.size() < 8 || std::memcmp(data.data(), magic, 8) != 0)
    throw Error(what + ": not a Hyojo model file");
  if (data.size() < header) throw Error(what + ": truncated model file (header incomplete)");
  Cursor head(data, 8, header, what);
  version_ = head.take<uint32_t>();
  head.take<uint32_t>();
  const uint64_t length = head.take<uint64_t>();
  if (version_ == 0 || version_ > max_version)
    throw Error(what + ": model format version " + std::to_string(version_) +
                " is newer than this Hyojo reads (up to " + std::to_string(max_version) +
                "); update Hyojo or rebuild the model");
  if (data.size() < header + 8 || length > data.size() - header - 8)
    throw Error(what + ": truncated model file (" + std::to_string(data.size()) + " bytes, expected " +
                std::to_string(header + length + 8) + ")");
  if (data.size() != header + length + 8)
    throw Error(what + ": damaged model file (" + std::to_string(data.size() - header - length - 8) +
                " unexpected trailing bytes)");
  uint64_t stored;
  std::memcpy(&stored, data.data() + header + length, 8);
  if (stored != fnv1a64(data.data() + header, length))
    throw Error(what + ": damaged model file (checksum mismatch)");

  Cursor c(data, header, header + length, what);
  while (!c.done()) {
    const uint16_t name_length = c.take<uint16_t>();
    const std::string name = c.take_bytes(name_length);
    Record r;
    r.type = static_cast<RecordType>(c.take<uint8_t>());
    if (element_size(r.type) == 0) throw Error(what + ": damaged model file (record '" + name + "' has an unknown type)");
    const uint8_t ndim = c.take<uint8_t>();
    // The element count is bounded by the payload before anything is allocated: a header that
    // claims 10^12 elements (or overflows 64 bits) is refused here.
    const uint64_t limit = length / element_size(r.type);
    uint64_t count = 1;
    for (uint8_t d = 0; d < ndim; ++d) {
      r.shape.push_back(c.take<uint64_t>());
      const uint64_t extent = r.shape.back();
      if (extent != 0 && count > limit / extent)
        throw Error(what + ": damaged model file (record '" + name + "' claims more elements than the file holds)");
      count *= extent;
    }
    const uint64_t bytes = c.take<uint64_t>();
    if (bytes != count * element_size(r.type))
      throw Error(what + ": damaged model file (record '" + name + "' has the wrong size)");
    if (records_.count(name)) throw Error(what + ": damaged model file (record '" + name + "' appears twice)");
    r.bytes = c.take_bytes(bytes);
    records_[name] = std::move(r);
  }
}

const Record& ArchiveReader::get(const std::string& name, RecordType type) const {
  auto it = records_.find(name);
  if (it == records_.end()) throw Error(what_ + ": model file lacks the field '" + name + "'");
  if (it->second.type != type) throw Error(what_ + ": model field '" + name + "' has the wrong type");
  return it->second;
}

std::string ArchiveReader::text(const std::string& name) const { return get(name, RecordType::Text).bytes; }

}  // namespace hyojo
