#pragma once
// Responses of the studio's HTTP handlers (private to src/server): JSON bodies, errors in the
// CLI's `error: ...` form, and files streamed from disk (Range requests work, for <audio> seeks).
#include <filesystem>
#include <string>

#include <httplib.h>
#include <nlohmann/json.hpp>

namespace t2s::server {

void send_json(httplib::Response& res, int status, const nlohmann::json& body);
// {"error": "error: MESSAGE"} (the prefix added unless MESSAGE has it).
void send_error(httplib::Response& res, int status, const std::string& message);
// Streams a regular file; `download_name` non-empty = Content-Disposition: attachment.
// 404 when the file is missing.
void send_file(httplib::Response& res, const std::filesystem::path& file, const std::string& mime,
               const std::string& download_name = {});
// The MIME type of a file served by the studio, from its extension.
std::string mime_type_for(const std::filesystem::path& file);

}  // namespace t2s::server
