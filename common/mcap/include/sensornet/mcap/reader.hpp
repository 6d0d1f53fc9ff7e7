#pragma once
// MCAP reader. Reader uses the index (Footer -> Summary -> Chunk Indexes) and reads only the
// chunks it needs; files without a summary are scanned once, and so are files whose footer or
// summary is missing or damaged (a recorder killed mid-run), with a notice(). A damaged chunk is
// skipped and reported in damage(); reading goes on with the next one. recover() scans from the
// start and hands out every complete message before the first damage.

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "sensornet/mcap/types.hpp"

namespace sensornet::mcap {

struct ReadOptions {
  std::vector<std::string> topics;                        // empty: all
  Timestamp start = 0;                                    // log_time >= start
  Timestamp end = std::numeric_limits<Timestamp>::max();  // log_time <= end
};

// A damaged chunk (or stretch of bytes) the Reader skipped.
struct Damage {
  std::uint64_t offset = 0;  // where the damaged record starts
  std::string what;          // what is wrong, without file and offset ("Chunk: CRC mismatch ...")
};

// Return false to stop.
using MessageCallback = std::function<bool(const Message&)>;

class Reader {
 public:
  // Opens and reads the summary. Throws Error naming the file (and offset) only when the file
  // cannot be read or is not MCAP (too short for the magic, bad magic). A file without its
  // footer, or whose footer or summary is damaged, is read by one linear scan instead: notice()
  // says why, damage() lists the chunks the scan skipped.
  explicit Reader(std::filesystem::path file);

  const Header& header() const { return header_; }
  const std::map<std::uint16_t, Schema>& schemas() const { return schemas_; }
  const std::map<std::uint16_t, Channel>& channels() const { return channels_; }
  const Statistics& statistics() const { return stats_; }
  const std::vector<ChunkIndex>& chunk_indexes() const { return chunk_indexes_; }
  // True when the summary came from the file's own Summary section (no scan needed).
  bool indexed() const { return indexed_; }
  // Empty when the file's ending (footer, summary) was whole or the file has no summary by
  // design; otherwise "FILE: offset N: what was wrong; scanned (how the data section ends)".
  const std::string& notice() const { return notice_; }
  // Every damaged chunk skipped so far, in the order found, each once: by the scan when the
  // file was scanned, else when for_each_message() came to it (a chunk damaged behind a whole
  // summary). Chunks outside the times or topics read are not looked at.
  const std::vector<Damage>& damage() const { return damage_; }
  // "FILE: offset N: what".
  std::string describe(const Damage& damage) const;
  std::uint64_t file_size() const { return size_; }
  const std::filesystem::path& file() const { return file_; }

  // Messages in log-time order (ties in file order). A damaged chunk (a CRC mismatch, bad
  // compression, a malformed record) is skipped and added to damage(); never throws for
  // damaged contents (only Error when the file can no longer be read).
  void for_each_message(const ReadOptions& options, const MessageCallback& callback);
  std::vector<Message> read_messages(const ReadOptions& options = {});

 private:
  void open_summary();  // header, footer and summary; throws Error when any is damaged
  void read_summary(std::uint64_t summary_start, std::uint64_t summary_end);
  std::string scan();  // one tolerant linear pass; returns how it ended ("": at DataEnd)
  void add_damage(std::uint64_t offset, std::string what);

  std::filesystem::path file_;
  std::ifstream in_;
  std::uint64_t size_ = 0;
  Header header_;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  Statistics stats_;
  std::vector<ChunkIndex> chunk_indexes_;
  bool indexed_ = false;
  bool loose_messages_ = false;  // scanned: messages outside chunks (read by another scan)
  std::string notice_;
  std::vector<Damage> damage_;
};

struct RecoverResult {
  Header header;
  std::map<std::uint16_t, Schema> schemas;
  std::map<std::uint16_t, Channel> channels;
  Statistics statistics;  // of the recovered messages (chunk_count: complete chunks)
  std::map<std::string, std::uint32_t> chunk_compressions;  // compression -> complete chunks
  bool complete = false;  // the whole file is intact, footer and magic included
  // When !complete: where the damage starts and what it is ("file: offset N: ...").
  std::optional<std::uint64_t> damage_offset;
  std::string error;
};

// Scans `file` from the start; `callback` (optional) receives every complete message in file
// order up to the first damage. Never throws for damaged contents (only for a file that
// cannot be opened, as Error); the damage is described in the result.
RecoverResult recover(const std::filesystem::path& file,
                      const std::function<void(const Message&)>& callback = {});

}  // namespace sensornet::mcap
