#pragma once
// Bounded reading of text files: a file is read whole only up to a size limit, a line only up
// to a length limit, so that a huge file, /dev/zero or a binary file given by mistake ends in
// an error naming the file and the limit instead of an allocation without bound. A NUL byte
// is an error too: no semex text format holds one, and a reader that stopped at it (C
// strings) would take the rest of a binary file for text.

#include <sys/stat.h>

#include <cstdint>
#include <cstring>
#include <fstream>
#include <istream>
#include <string>

#include "semex/base/error.hpp"

namespace semex {

/// Throws semex::Error unless `path` names something that can be read as a file: a
/// directory, or a path that does not exist, is named as such.
inline void CheckReadableFile(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) throw Error(path, "", "no such file");
  if (S_ISDIR(st.st_mode)) throw Error(path, "", "is a directory, not a file");
}

/// The line number (1-based) of byte `offset` of `text`.
inline int LineOf(const std::string& text, size_t offset) {
  int line = 1;
  for (size_t i = 0; i < offset && i < text.size(); ++i) line += text[i] == '\n';
  return line;
}

/// Throws semex::Error naming `source` and the line when `text` holds a NUL byte.
inline void RefuseNulBytes(const std::string& text, const std::string& source) {
  const size_t nul = text.find('\0');
  if (nul != std::string::npos) {
    throw Error(source, "line " + std::to_string(LineOf(text, nul)), "holds a NUL byte (a binary file, not text)");
  }
}

/// Whether `s` is valid UTF-8 (names end up in JSON, which holds nothing else).
inline bool IsValidUtf8(const std::string& s) {
  size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    size_t n = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      n = 1;
      cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      n = 2;
      cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      n = 3;
      cp = c & 0x07;
    } else {
      return false;
    }
    for (size_t k = 1; k <= n; ++k) {
      if (i + k >= s.size()) return false;
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    // Overlong forms, surrogates and code points beyond U+10FFFF are not UTF-8.
    if ((n == 1 && cp < 0x80) || (n == 2 && cp < 0x800) || (n == 3 && cp < 0x10000) || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) {
      return false;
    }
    i += n + 1;
  }
  return true;
}

/// The whole content of a text file of at most `max_bytes`. Throws semex::Error naming the
/// file when it cannot be opened, is a directory, is larger (naming `limit` and the size),
/// or holds a NUL byte. Reads in blocks, so a device that never ends stops at the limit.
inline std::string ReadTextFile(const std::string& path, std::uint64_t max_bytes, const std::string& limit) {
  CheckReadableFile(path);
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path, "", "cannot open file");
  std::string text;
  char block[1 << 16];
  while (in) {
    in.read(block, sizeof(block));
    const std::streamsize got = in.gcount();
    if (got <= 0) break;
    if (text.size() + static_cast<std::uint64_t>(got) > max_bytes) {
      throw Error(path, "", "larger than " + std::to_string(max_bytes) + " bytes (" + limit + ")");
    }
    text.append(block, static_cast<size_t>(got));
  }
  if (in.bad()) throw Error(path, "", "read error");
  RefuseNulBytes(text, path);
  return text;
}

/// std::getline with a length limit: reads the next line of `in` into `line` (without the
/// newline); false at the end of the input. Throws semex::Error naming `source`, the line
/// number `line_no` and `limit` when a line is longer than `max_bytes`, or holds a NUL byte.
inline bool GetLineBounded(std::istream& in, std::string* line, std::uint64_t max_bytes, const std::string& source, int line_no,
                           const std::string& limit) {
  line->clear();
  std::streambuf* buf = in.rdbuf();
  bool any = false;
  while (true) {
    const int c = buf->sbumpc();
    if (c == std::char_traits<char>::eof()) {
      in.setstate(std::ios::eofbit);
      return any;
    }
    any = true;
    if (c == '\n') return true;
    if (c == 0) throw Error(source, "line " + std::to_string(line_no), "holds a NUL byte (a binary file, not text)");
    if (line->size() >= max_bytes) {
      throw Error(source, "line " + std::to_string(line_no), "longer than " + std::to_string(max_bytes) + " bytes (" + limit + ")");
    }
    line->push_back(static_cast<char>(c));
  }
}

}  // namespace semex
