// Reading whole files, and writing outputs so that a careless path cannot
// destroy anything. Every vdpm writer (the CLI's encode, decode and stream,
// WriteMeshFile) goes through WriteOutputFile.
//
// WriteOutputFile(path, bytes) acts on what `path` is when it writes:
//  * nothing, or a regular file: the bytes go to a new temporary file in the
//    same directory (TemporaryFile: created with O_EXCL under an
//    unpredictable name, so nothing planted there is written through) which
//    is renamed over `path` once complete. A failed write leaves `path` as it
//    was and no temporary file.
//  * a character device or a FIFO (/dev/null, /dev/stdout on a terminal, a
//    named pipe), also through symbolic links: written directly, never
//    replaced. What reached the device before a failure stays there.
//  * the file open as standard output (/dev/stdout redirected to a file):
//    written to file descriptor 1 directly, at its offset.
//  * a directory, a symbolic link to anything else, a block device or a
//    socket: refused with an error naming what it is; nothing is touched.
// CheckOutputPath applies the same rules without writing and also refuses a
// path that is one of the inputs, compared by device and inode (so another
// spelling or a hard link of the input counts): call it before the work.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "bitstream/status.h"

namespace vdpm {

// Reads a whole file (a regular file, a FIFO or a device); a directory or an
// unreadable file is an error naming `path`, never an exception.
StatusOr<std::vector<uint8_t>> ReadFileBytes(const std::string& path);
// A file that a document (a glTF's buffer or image, an OBJ's material
// library or texture) names by the relative path `name`: read only when it
// is a regular file inside `directory` (symbolic links and ".." resolved
// first), at most 1 GiB, so that an untrusted document reads nothing else
// (no /dev/zero, no FIFO, nothing outside). The error says which rule failed.
StatusOr<std::vector<uint8_t>> ReadFileInside(const std::string& directory, const std::string& name);
// The checks of ReadFileInside without the read: the file's resolved path
// (links and ".." resolved), so that a reader can tell two names of one file
// apart and read it once (an OBJ naming one texture a thousand ways must
// not hold a thousand copies).
StatusOr<std::string> ResolveFileInside(const std::string& directory, const std::string& name);

Status WriteOutputFile(const std::string& path, const std::vector<uint8_t>& bytes);
// Ok if WriteOutputFile(path, ...) would write, and `path` is none of
// `inputs` (paths that do not exist are ignored).
Status CheckOutputPath(const std::string& path, const std::vector<std::string>& inputs);
// Whether `path` names the file open as standard output (so that a program
// prints its messages elsewhere).
bool IsStandardOutput(const std::string& path);

// A temporary file beside `target`, removed when destroyed unless renamed
// over `target`, and (after RemoveTemporaryFilesOnSignal) when the process
// is interrupted (the first 16 that exist at once in a process).
class TemporaryFile {
 public:
  static StatusOr<TemporaryFile> CreateBeside(const std::string& target);
  TemporaryFile(TemporaryFile&& other) noexcept;
  TemporaryFile& operator=(TemporaryFile&&) = delete;
  ~TemporaryFile();

  const std::string& path() const { return path_; }
  Status Write(const uint8_t* data, size_t size);
  // Closes the file and renames it over `target`; then nothing is removed.
  Status RenameOverTarget();

 private:
  TemporaryFile(std::string target, std::string path, int fd, int slot)
      : target_(std::move(target)), path_(std::move(path)), fd_(fd), slot_(slot) {}
  void Discard();

  std::string target_, path_;
  int fd_ = -1;
  int slot_ = -1;  // in the table the signal handler reads, or -1
};

// Installs handlers for SIGINT, SIGTERM and SIGHUP (those not ignored) that
// remove every TemporaryFile of the process and then die of the signal as
// before. For programs; a library leaves the signals alone. SIGKILL cannot
// be caught: a killed writer can leave its temporary file (NAME.tmp-XXXXXX).
void RemoveTemporaryFilesOnSignal();

}  // namespace vdpm
