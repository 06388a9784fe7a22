// Where a decoder gets a file's bytes: all of it in memory, or byte ranges
// on demand (a seekable file here; an HTTP range request in an application).
#pragma once

#include <cstdint>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bitstream/status.h"

namespace vdpm {

class ByteSource {
 public:
  virtual ~ByteSource() = default;
  // Total size of the file in bytes.
  virtual uint64_t size() const = 0;
  // Reads exactly `length` bytes at `offset` into `out`, or fails.
  virtual Status Read(uint64_t offset, size_t length, std::vector<uint8_t>* out) = 0;
};

// A source over a caller-owned buffer, which must outlive the source.
class MemorySource : public ByteSource {
 public:
  MemorySource(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  uint64_t size() const override { return size_; }
  Status Read(uint64_t offset, size_t length, std::vector<uint8_t>* out) override;

 private:
  const uint8_t* data_;
  size_t size_;
};

// A source over a file opened for reading; every Read is one seek and read.
class FileSource : public ByteSource {
 public:
  static StatusOr<std::unique_ptr<FileSource>> Open(const std::string& path);
  ~FileSource() override;
  uint64_t size() const override { return size_; }
  Status Read(uint64_t offset, size_t length, std::vector<uint8_t>* out) override;

 private:
  FileSource(std::FILE* file, uint64_t size) : file_(file), size_(size) {}
  std::FILE* file_;
  uint64_t size_;
};

}  // namespace vdpm
