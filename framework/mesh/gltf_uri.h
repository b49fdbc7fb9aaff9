// prtlab/mesh/gltf_uri.h — a glTF buffer's data: URI checked before tinygltf decodes it
// (internal to mesh/).
//
// tinygltf 2.7 decodes base64 up to the first character outside the alphabet and keeps that
// prefix, and on a failure quotes the whole URI in its message (a 100 MB embedded buffer in
// one error line). Here the URI's form, alphabet and decoded length are checked against the
// buffer's byteLength first, with messages that quote at most a few dozen characters of it.
#pragma once

#include <cstdint>
#include <string>

namespace prt::gltf {

/// InputError(path, field, …) unless uri is "data:<mime>;base64,<payload>" with tinygltf's
/// mimes (application/octet-stream, application/gltf-buffer, image/png, image/jpeg, image/bmp,
/// image/gif, text/plain), a payload of base64 characters with at most two '=' of padding at
/// the end, and a decoded length equal to byte_length (when byte_length >= 0).
void check_data_uri(const std::string& path, const std::string& field, const std::string& uri,
                    int64_t byte_length);

/// msg with each "data:…" run longer than 48 characters cut to its first 40 and its length.
std::string shorten_data_uris(const std::string& msg);

}  // namespace prt::gltf
