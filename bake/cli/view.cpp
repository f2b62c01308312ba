// `wavanim view FILES... [--port N] [--prior P.wprior]`: serves the browser
// viewer (web/, built by scripts/build_web.sh) and exactly the given files on
// 127.0.0.1, and prints the URL (docs/viewer.md). The server answers a fixed
// table of paths — the page's own files, /files.json, /files/NAME for each
// given file, /prior.wprior — and 404 for anything else, so no request can
// reach another file of the machine. Files are read when requested (a clip
// re-baked while the page is open is served new).
#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <httplib.h>
#include <nlohmann/json.hpp>

#include "arguments.h"
#include "commands.h"
#include "wavanim/bake/default_assets.h"
#include "wavanim/bake/folder_walk.h"
#include "wavanim/base/error.h"
#include "wavanim/base/text_scanner.h"

namespace wavanim::cli {
namespace {

// Files the page may be given, by extension: what the viewer opens.
const char* kViewableExtensions[] = {".bvh", ".amc", ".asf", ".gltf", ".glb", ".bin", ".wclip", ".wprior", ".svg", ".json", ".csv"};

bool Viewable(const std::string& name) {
  const std::string ext = LowerExtension(name);
  for (const char* e : kViewableExtensions)
    if (ext == e) return true;
  return false;
}

std::string ContentType(const std::string& name) {
  const std::string ext = LowerExtension(name);
  if (ext == ".html") return "text/html; charset=utf-8";
  if (ext == ".js" || ext == ".mjs") return "text/javascript; charset=utf-8";
  if (ext == ".css") return "text/css; charset=utf-8";
  if (ext == ".wasm") return "application/wasm";
  if (ext == ".json" || ext == ".gltf") return "application/json";
  if (ext == ".svg") return "image/svg+xml";
  if (ext == ".png") return "image/png";
  if (ext == ".csv" || ext == ".bvh" || ext == ".amc" || ext == ".asf") return "text/plain; charset=utf-8";
  return "application/octet-stream";
}

// 0 when 127.0.0.1:port can be bound, else the system's error number; port
// 0 always can. Checked before the server binds so that the error names the
// cause (httplib's bind reports only failure).
int PortProblem(int port) {
  if (port == 0) return 0;
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return errno;
  sockaddr_in address{};
  address.sin_family = AF_INET;
  address.sin_port = htons(static_cast<std::uint16_t>(port));
  address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);  // as httplib binds: a port in TIME_WAIT is free
  const int problem = ::bind(fd, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0 ? errno : 0;
  ::close(fd);
  return problem;
}

struct ServedFile {
  std::filesystem::path path;
  std::string content_type;
};

}  // namespace

int View(const std::vector<std::string>& argv) {
  const Arguments args(argv, {"port", "prior", "web"}, {});
  if (args.help()) {
    std::printf("usage: wavanim view [FILES or FOLDERS...] [--port N] [--prior P.wprior] [--web DIR]\n\n"
                "Serves the browser viewer and the given files on http://127.0.0.1:N/ (default port 8765; 0 picks a free\n"
                "one) and prints the URL; Ctrl-C stops it. The page plays clips (.bvh, .amc with its .asf, .gltf/.glb,\n"
                ".wclip), bakes them to compare original and compressed, blends, runs a crowd and the MAP poser, and shows\n"
                "`wavanim rd` plots (.svg) and bake reports (.json). A folder gives the files directly in it that the\n"
                "viewer opens. More files can be dropped onto the page.\n"
                "--prior: the poser's prior (default: the default prior, docs/poser.md#default-prior, when installed).\n"
                "--web: the built page (default: share/wavanim/web beside the tool; scripts/build_web.sh builds it).\n"
                "Only loopback is bound, and only the page's files and FILES are served (any other path: 404).\n");
    return 0;
  }
  const int port = args.integer("port", 8765, 0, 65535);

  // The table of everything the server answers: the given files first (checked before anything else).
  std::map<std::string, ServedFile> routes;

  nlohmann::ordered_json listing;
  listing["files"] = nlohmann::json::array();
  // A folder stands for the viewable files directly in it, by name.
  std::vector<std::string> files;
  for (const std::string& given : args.positional()) {
    std::error_code error;
    if (!std::filesystem::is_directory(given, error)) {
      files.push_back(given);
      continue;
    }
    std::vector<std::string> inside;
    for (const auto& entry : std::filesystem::directory_iterator(given, error))
      if (entry.is_regular_file(error) && Viewable(entry.path().string())) inside.push_back(entry.path().string());
    if (inside.empty()) throw ImportError(given, "", "a folder with no file the viewer opens");
    std::sort(inside.begin(), inside.end());
    files.insert(files.end(), inside.begin(), inside.end());
  }
  for (const std::string& file : files) {
    std::error_code error;
    if (!std::filesystem::is_regular_file(file, error)) throw ImportError(file, "", "not a regular file");
    const std::string name = std::filesystem::path(file).filename().string();
    const std::string ext = LowerExtension(name);
    if (!Viewable(name)) throw ImportError(file, "", "the viewer does not open '" + ext + "' files (it takes .bvh, .amc/.asf, .gltf/.glb, .wclip, .wprior, .svg, .json)");
    const std::string route = "/files/" + name;
    if (routes.count(route)) throw UsageError("two files are named " + name + ": the page knows files by name, give one of them");
    routes[route] = {std::filesystem::absolute(file), ContentType(name)};
    listing["files"].push_back({{"name", name}, {"bytes", std::filesystem::file_size(file)}});
  }
  std::optional<std::filesystem::path> prior;
  if (const auto named = args.value("prior")) {
    if (!std::filesystem::is_regular_file(*named)) throw ImportError(*named, "", "not a regular file");
    prior = std::filesystem::absolute(*named);
  } else {
    prior = DefaultPriorPath();
  }
  std::optional<std::filesystem::path> page;
  if (const auto web = args.value("web")) {
    if (!std::filesystem::is_regular_file(std::filesystem::path(*web) / "index.html")) throw Error(*web + ": not a built viewer page (no index.html)");
    page = *web;
  } else {
    page = ViewerPagePath();
  }
  if (!page) throw Error("the viewer page is not built: run `bash scripts/build_web.sh build/release` (docs/viewer.md), or give --web DIR");

  for (const auto& entry : std::filesystem::directory_iterator(*page)) {
    if (!entry.is_regular_file()) continue;
    const std::string name = entry.path().filename().string();
    if (!routes.emplace("/" + name, ServedFile{entry.path(), ContentType(name)}).second)
      throw Error(entry.path().string() + ": the page has a file of a reserved name");
  }
  routes["/"] = routes.at("/index.html");
  listing["prior"] = prior ? nlohmann::json(prior->filename().string()) : nlohmann::json(nullptr);
  if (prior) routes["/prior.wprior"] = {*prior, "application/octet-stream"};
  const std::string listing_text = listing.dump();

  if (const int problem = PortProblem(port); problem != 0)
    throw Error("cannot serve on 127.0.0.1:" + std::to_string(port) + ": " + std::strerror(problem) +
                (problem == EADDRINUSE ? " (another program listens there: choose another with --port N, or --port 0 for any free port)" : ""));

  httplib::Server server;
  server.set_payload_max_length(0);  // the server takes no bodies
  auto answer = [&](const httplib::Request& request, httplib::Response& response) {
    if (request.path == "/files.json") {
      response.set_content(listing_text, "application/json");
      response.set_header("Cache-Control", "no-store");
      return;
    }
    const auto it = routes.find(request.path);
    if (it == routes.end()) {
      response.status = 404;
      response.set_content("not found\n", "text/plain");
      return;
    }
    try {
      response.set_content(ReadFileBytes(it->second.path.string(), std::uint64_t{1} << 30), it->second.content_type);
      response.set_header("Cache-Control", "no-store");
      // Cross-origin isolation (everything is same-origin): the page's clock then has
      // microsecond resolution, not the 100 us of a plain page, for the solve and decode times it shows.
      response.set_header("Cross-Origin-Opener-Policy", "same-origin");
      response.set_header("Cross-Origin-Embedder-Policy", "require-corp");
    } catch (const std::exception& e) {
      response.status = 500;
      response.set_content(std::string(e.what()) + "\n", "text/plain");
    }
  };
  server.Get(R"(.*)", answer);
  // Every other method is refused by httplib itself (it has no handler for them).
  int bound = port;
  if (port == 0) {
    bound = server.bind_to_any_port("127.0.0.1");
    if (bound < 0) throw Error("cannot serve on 127.0.0.1: no free port");
  } else if (!server.bind_to_port("127.0.0.1", port)) {
    throw Error("cannot serve on 127.0.0.1:" + std::to_string(port) + " (choose another with --port N, or --port 0 for any free port)");
  }
  std::printf("wavanim view: serving %zu file%s%s at http://127.0.0.1:%d/ (Ctrl-C stops)\n", files.size(),
              files.size() == 1 ? "" : "s", prior ? (" and the prior " + prior->string()).c_str() : "", bound);
  std::fflush(stdout);
  if (!server.listen_after_bind()) throw Error("the server on 127.0.0.1:" + std::to_string(bound) + " stopped");
  return 0;
}

}  // namespace wavanim::cli
