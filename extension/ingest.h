// Ingesting one BVH file: the one path behind both SQL's bvh_import() and
// posesketch-load. Each clip is written in a transaction of its own (a
// SAVEPOINT when the caller has one open), rolled back on any error so that
// nothing of a bad file remains. A file whose content
// (sha256) is already imported is skipped, or with replace re-imported in
// place of the old clip. The file is hashed ahead of parsing only when a
// clip of the same byte size exists; otherwise the digest comes out of the
// single parsing pass and is checked at the end.
#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include "clip_writer.h"
#include "ingest/clip_pipeline.h"
#include "ingest/clip_queue.h"
#include "sqlite_api.h"
#include "statement.h"

namespace posesketch {

struct IngestOptions {
    std::optional<UpAxis> up;  // forced; nullopt ("auto"): told from the skeleton
    RoleOverrides roles;
    bool replace = false;
    std::string name;  // the clip's name; empty: the file name without ".bvh"
    BvhLimits limits;
};

// The clip that already holds a skipped file's content, as it was imported.
struct ExistingClip {
    std::string name;
    std::string source_path;
    UpAxis up = UpAxis::y;
    std::string role_overrides_json = "{}";  // canonical
};

struct IngestResult {
    bool imported = false;     // false: skipped, its content was already imported
    std::int64_t clip_id = 0;  // the new clip, or the one already holding this content
    long frame_count = 0;
    bool indexed = false;
    std::string missing_roles;  // "left_knee, left_ankle" when not indexed
    std::vector<ClipWarning> warnings;  // of an imported clip, as stored in clip_warnings
    ExistingClip existing;              // when skipped: the clip that holds the content
};

// Every failure to ingest one file; what() reads "path:line: reason" for
// errors in the file, "path: reason" otherwise.
class IngestError : public std::runtime_error {
public:
    using std::runtime_error::runtime_error;
};

// Asked with the file's sha256 when it was hashed before parsing; false
// means: stop, do not parse.
using ContentHashCheck = std::function<bool(const std::string& sha256)>;
// Produces one clip's events into sink: optionally the content hash first,
// then process_clip's events (or a replay of them from a ClipQueue).
using ClipProducer = std::function<void(const ContentHashCheck& content_hash, EncodedClipSink& sink)>;

class Ingester {
public:
    // Creates the schema when the database has none, checks its version and
    // reads the index settings every clip is keyed with.
    explicit Ingester(sqlite3* db);

    // The pipeline's options for a file ingested with these options. Throws
    // std::invalid_argument for role overrides that cannot be stored.
    ClipOptions clip_options(const IngestOptions& options) const;
    // Some clip has this byte size, so a file of that size is hashed first.
    bool size_imported(std::uint64_t byte_size);
    void set_progress(std::function<void(long frames)> progress) { writer_.set_progress(std::move(progress)); }

#ifndef POSESKETCH_NO_FILE_ACCESS
    // Reads, parses and writes one file on this thread.
    IngestResult ingest_file(const std::string& path, const IngestOptions& options);
#endif
    // Parses and writes BVH text held in memory (a BLOB, an upload), as
    // ingest_file does a file's; options.name is required. Messages name it
    // "BLOB 'name'" (blob_display_name); the clip's source_path is empty.
    IngestResult ingest_bytes(std::string_view bvh, const IngestOptions& options);
    // The same, with the clip's events produced elsewhere (for example a
    // ClipQueue filled by a parser thread). Throws IngestError.
    IngestResult ingest(const std::string& path, const IngestOptions& options, const ClipProducer& producer);

private:
    // path names the clip in messages (and its default name); source_path is stored.
    IngestResult ingest_clip(const std::string& path, const std::string& source_path, const IngestOptions& options,
                             const ClipProducer& producer);
    std::int64_t clip_with_content(const std::string& sha256);
    ExistingClip describe_clip(std::int64_t clip_id);

    sqlite3* db_;
    IndexConfig config_;
    ClipWriter writer_;
    Statement find_content_;
    Statement find_size_;
    Statement next_clip_id_;
    Statement describe_clip_;
};

// Role overrides as a user gives them ({"left_wrist": "lHand"}), through the
// bounds every JSON input has (json_input.h) and then parse_role_overrides.
// Throws std::invalid_argument naming the problem.
RoleOverrides read_role_overrides(const std::string& json_text);

// How messages name a clip given as bytes: BLOB 'walk'.
std::string blob_display_name(const std::string& name);

// The clip name of a file: its name without a ".bvh" extension (any case).
std::string clip_name_for_path(const std::string& path);

#ifndef POSESKETCH_NO_FILE_ACCESS
// Lower-case hex sha256 of a file's bytes.
std::string sha256_of_file(const std::string& path);
#endif

}  // namespace posesketch
