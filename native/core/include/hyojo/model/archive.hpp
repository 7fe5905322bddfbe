// A small binary record format: header (magic, version, length), named typed arrays, checksum.
#pragma once
#include <cstdint>
#include <map>
#include <string>
#include <vector>

namespace hyojo {

enum class RecordType : uint8_t { F32 = 1, F64 = 2, I32 = 3, Text = 4 };

struct Record {
  RecordType type = RecordType::F64;
  std::vector<uint64_t> shape;
  std::string bytes;  // raw little-endian payload, or the text
};

class ArchiveWriter {
 public:
  void add(const std::string& name, RecordType type, std::vector<uint64_t> shape, const void* data,
           size_t bytes);
  void add_text(const std::string& name, const std::string& text);
  // magic (8) | version u32 | flags u32 | payload length u64 | payload | FNV-1a-64 of payload
  std::string finish(const char magic[8], uint32_t version) const;

 private:
  std::string payload_;
};

class ArchiveReader {
 public:
  // Validates magic, version (<= max_version), length and checksum; `what` names the file.
  ArchiveReader(const std::string& data, const char magic[8], uint32_t max_version, const std::string& what);
  uint32_t version() const { return version_; }
  bool has(const std::string& name) const { return records_.count(name) > 0; }
  const Record& get(const std::string& name, RecordType type) const;
  std::string text(const std::string& name) const;
  const std::string& what() const { return what_; }
  const std::map<std::string, Record>& records() const { return records_; }

 private:
  std::map<std::string, Record> records_;
  uint32_t version_ = 0;
  std::string what_;
};

// FNV-1a 64 with offset basis 1469598103934665603 (not the published 14695981039346656037): the
// checksum every model file already carries, so it stays.
uint64_t fnv1a64(const char* data, size_t size);

}  // namespace hyojo
