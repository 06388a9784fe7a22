// Byte-level writing and reading: little-endian integers, IEEE floats and
// LEB128 varints, as defined in spec/vdpm-format.md section "Conventions".
//
// ByteReader never reads outside its buffer. Every read past the end, every
// malformed varint and every explicit Fail() sets a sticky error flag; after
// that, reads return zero. Callers read a whole structure and check ok() once,
// as dav1d's bit reader does.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace vdpm {

class ByteWriter {
 public:
  void U8(uint8_t v) { bytes_.push_back(v); }
  void U16(uint16_t v);
  void U32(uint32_t v);
  void U64(uint64_t v);
  void F32(float v);
  void F64(double v);
  // Unsigned LEB128, minimal length (at most 10 bytes).
  void Varint(uint64_t v);
  // Zigzag-mapped signed varint: 0, -1, 1, -2, ... -> 0, 1, 2, 3, ...
  void SignedVarint(int64_t v);
  void Bytes(const void* data, size_t size);
  void Bytes(const std::vector<uint8_t>& data) { Bytes(data.data(), data.size()); }

  size_t size() const { return bytes_.size(); }
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  std::vector<uint8_t> Take() { return std::move(bytes_); }

 private:
  std::vector<uint8_t> bytes_;
};

class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  explicit ByteReader(const std::vector<uint8_t>& v) : ByteReader(v.data(), v.size()) {}

  uint8_t U8();
  uint16_t U16();
  uint32_t U32();
  uint64_t U64();
  float F32();
  double F64();
  // Rejects (sets the error flag on) encodings longer than 10 bytes, values
  // above 2^64-1 and non-minimal encodings.
  uint64_t Varint();
  int64_t SignedVarint();
  // A varint that must not exceed `max`; larger values fail with `what`.
  uint64_t VarintAtMost(uint64_t max, const char* what);
  // Returns a pointer to `size` bytes inside the buffer, or nullptr (and fails)
  // when fewer remain.
  const uint8_t* Bytes(size_t size);

  // Records the first failure; later failures keep the first message.
  void Fail(const std::string& message);
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }

  size_t position() const { return pos_; }
  size_t remaining() const { return ok() ? size_ - pos_ : 0; }
  bool at_end() const { return pos_ == size_; }

 private:
  bool Need(size_t n);

  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  std::string error_;
};

}  // namespace vdpm
