// Writes output files whole or not at all. The bytes go to a temporary file
// beside the destination (".NAME.wavanim-tmp.PID.N"), flushed, then renamed
// over it. A command's outputs are committed together: an OutputSet renames
// its files only when every one was written, and removes its temporaries when
// it is destroyed uncommitted (an error), or when the process gets SIGINT,
// SIGTERM or SIGHUP. Temporaries left by a process that was killed outright
// (kill -9, power loss) are removed by the next write into that folder, and
// folder inputs skip them (IsOutputTemporary).
#pragma once

#include <mutex>
#include <string>
#include <string_view>
#include <vector>

namespace wavanim {

class OutputSet {
 public:
  OutputSet() = default;
  OutputSet(const OutputSet&) = delete;
  OutputSet& operator=(const OutputSet&) = delete;
  ~OutputSet();  // removes what was not committed

  // Writes `bytes` to a temporary beside `path`; throws wavanim::Error naming
  // the path on any failure. Thread-safe.
  void Add(const std::string& path, std::string_view bytes);
  // Renames every added file to its destination; throws on failure (the
  // remaining temporaries are removed).
  void Commit();

 private:
  struct Pending {
    std::string temp, path;
    int slot;  // in the signal-cleanup table, or -1
  };
  std::mutex mutex_;  // guards pending_ (a folder bake adds from several threads)
  std::vector<Pending> pending_;
};

// One file: OutputSet with one Add and Commit.
void WriteFileAtomically(const std::string& path, std::string_view bytes);

// True for a file name of the temporaries above (and of earlier versions'
// ".NAME.tmp.XXXXXX"): folder walks skip them.
bool IsOutputTemporary(std::string_view file_name);

}  // namespace wavanim
