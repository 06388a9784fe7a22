#include "codec/io/byte_source.h"

#include <sys/stat.h>

#include <cerrno>
#include <cstring>

namespace vdpm {

Status MemorySource::Read(uint64_t offset, size_t length, std::vector<uint8_t>* out) {
  if (offset > size_ || length > size_ - offset) return Status::Error("read past the end of the data");
  out->assign(data_ + offset, data_ + offset + length);
  return Status();
}

StatusOr<std::unique_ptr<FileSource>> FileSource::Open(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status::Error("cannot open " + path + ": " + std::strerror(errno));
  // A directory opens and even seeks (to a size that means nothing).
  struct stat st;
  if (::fstat(::fileno(f), &st) == 0 && S_ISDIR(st.st_mode)) {
    std::fclose(f);
    return Status::Error("cannot read " + path + ": " + std::strerror(EISDIR));
  }
  if (std::fseek(f, 0, SEEK_END) != 0) {
    std::fclose(f);
    return Status::Error("cannot seek in " + path);
  }
  long size = std::ftell(f);
  if (size < 0) {
    std::fclose(f);
    return Status::Error("cannot size " + path);
  }
  return std::unique_ptr<FileSource>(new FileSource(f, static_cast<uint64_t>(size)));
}

FileSource::~FileSource() { std::fclose(file_); }

Status FileSource::Read(uint64_t offset, size_t length, std::vector<uint8_t>* out) {
  if (offset > size_ || length > size_ - offset) return Status::Error("read past the end of the file");
  out->resize(length);
  if (std::fseek(file_, static_cast<long>(offset), SEEK_SET) != 0 ||
      std::fread(out->data(), 1, length, file_) != length)
    return Status::Error("read error");
  return Status();
}

}  // namespace vdpm
