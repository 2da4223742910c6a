#pragma once
/// @file
/// Checks on the raw text of an input file before it is parsed (problem files, mesh files).

#include <string>
#include <string_view>

namespace fbv::clf {

/// Throws bounds::InputError("path:line:col: ...") at the first byte of `text` that is not part
/// of a well-formed UTF-8 sequence (RFC 3629: no overlong forms, no surrogates U+D800..U+DFFF, no
/// code point above U+10FFFF, no truncated sequence), and at the first NUL byte. The column counts
/// characters (code points) from 1, as the YAML parser's marks do; a UTF-8 byte order mark at the
/// start is allowed. Everything the tool reads ends up in its UTF-8 JSON documents, so a file that
/// is not UTF-8 is rejected when it is loaded, before any computation.
void CheckUtf8(std::string_view text, const std::string& path);

}  // namespace fbv::clf
