#include "http-responses.h"

#include <fstream>
#include <map>
#include <memory>
#include <system_error>

namespace t2s::server {
namespace fs = std::filesystem;

void send_json(httplib::Response& res, int status, const nlohmann::json& body) {
  res.status = status;
  res.set_content(body.dump(), "application/json");
}

void send_error(httplib::Response& res, int status, const std::string& message) {
  const bool prefixed = message.rfind("error: ", 0) == 0;
  send_json(res, status, {{"error", prefixed ? message : "error: " + message}});
}

void send_file(httplib::Response& res, const fs::path& file, const std::string& mime, const std::string& download_name) {
  std::error_code ec;
  const auto size = fs::is_regular_file(file, ec) ? fs::file_size(file, ec) : 0;
  auto in = std::make_shared<std::ifstream>(file, std::ios::binary);
  if (ec || !fs::is_regular_file(file) || !*in) {
    send_error(res, 404, "no such file");
    return;
  }
  if (!download_name.empty()) res.set_header("Content-Disposition", "attachment; filename=\"" + download_name + "\"");
  // status left unset: httplib answers 200, or 206 for a Range request
  res.set_content_provider(static_cast<std::size_t>(size), mime, [in](std::size_t offset, std::size_t length, httplib::DataSink& sink) {
    char buffer[64 * 1024];
    in->clear();
    in->seekg(static_cast<std::streamoff>(offset));
    while (length > 0) {
      const std::size_t n = std::min(length, sizeof buffer);
      in->read(buffer, static_cast<std::streamsize>(n));
      const auto got = static_cast<std::size_t>(in->gcount());
      if (got == 0 || !sink.write(buffer, got)) return false;
      length -= got;
    }
    return true;
  });
}

std::string mime_type_for(const fs::path& file) {
  static const std::map<std::string, std::string> types = {
      {".html", "text/html; charset=utf-8"}, {".js", "text/javascript"},     {".mjs", "text/javascript"},
      {".css", "text/css"},                  {".json", "application/json"},  {".svg", "image/svg+xml"},
      {".png", "image/png"},                 {".ico", "image/x-icon"},       {".woff2", "font/woff2"},
      {".glb", "model/gltf-binary"},         {".npz", "application/zip"},    {".csv", "text/csv"},
      {".srt", "application/x-subrip"},      {".mp4", "video/mp4"},          {".txt", "text/plain; charset=utf-8"},
      {".wasm", "application/wasm"}};
  auto it = types.find(file.extension().string());
  return it == types.end() ? "application/octet-stream" : it->second;
}

}  // namespace t2s::server
