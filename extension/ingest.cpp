#include "ingest.h"

#include <filesystem>
#include <system_error>

#include "database.h"
#include "sha256.h"
#include "transaction.h"

namespace posesketch {

namespace {

// The content turned out to be imported already (found after parsing).
struct AlreadyImported {
    std::int64_t clip_id;
};

// Between the producer and the writer: remembers what the result reports and
// checks the content hash once the parse has computed it.
class CheckedSink final : public EncodedClipSink {
public:
    using FindContent = std::function<std::int64_t(const std::string&)>;
    CheckedSink(ClipWriter& writer, bool replace, FindContent find)
        : writer_(writer), replace_(replace), find_(std::move(find)) {}

    // The old clip has already been removed after an early hash.
    void content_checked() { checked_ = true; }

    void begin_clip(const Skeleton& skeleton, const RigMapping& mapping, const MotionHeader& motion,
                    UpAxis up) override {
        result.missing_roles = mapping.missing_text();
        writer_.begin_clip(skeleton, mapping, motion, up);
    }
    void frame(long index, const double* values, const BoneFrame* features,
               const std::array<PartKey, kPartCount>* keys) override {
        writer_.frame(index, values, features, keys);
    }
    void encoded_frame(long index, std::string_view channels, const unsigned char* vectors,
                       const std::array<PartKey, kPartCount>* keys) override {
        writer_.encoded_frame(index, channels, vectors, keys);
    }
    void segment(const Segment& segment) override { writer_.segment(segment); }
    void end_clip(const ClipSummary& summary) override {
        if (!checked_) {
            if (const std::int64_t existing = find_(summary.sha256)) {
                if (!replace_) throw AlreadyImported{existing};
                writer_.delete_clip(existing);
            }
        }
        writer_.end_clip(summary);
        result.imported = true;
        result.frame_count = summary.frame_count;
        result.indexed = summary.indexed;
        result.warnings = summary.warnings;
        ended = true;
    }

    IngestResult result;
    bool ended = false;

private:
    ClipWriter& writer_;
    bool replace_;
    FindContent find_;
    bool checked_ = false;
};

bool starts_with(const std::string& s, const std::string& prefix) {
    return s.size() >= prefix.size() && s.compare(0, prefix.size(), prefix) == 0;
}

// Messages that do not already start with the path get it in front.
std::string with_path(const std::string& path, const std::string& message) {
    if (starts_with(message, path + ":")) return message;
    return path + ": " + message;
}

}  // namespace

std::string clip_name_for_path(const std::string& path) {
    std::string name = std::filesystem::path(path).filename().string();
    if (name.size() > 4) {
        std::string ext = name.substr(name.size() - 4);
        for (char& c : ext) c = static_cast<char>(c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c);
        if (ext == ".bvh") name.resize(name.size() - 4);
    }
    return name;
}

#ifndef POSESKETCH_NO_FILE_ACCESS
std::string sha256_of_file(const std::string& path) {
    FileSource file(path);
    Sha256 sha;
    char buf[1 << 16];
    for (std::size_t n; (n = file.read(buf, sizeof buf)) > 0;) sha.update(buf, n);
    return sha.hex_digest();
}
#endif

Ingester::Ingester(sqlite3* db)
    : db_(db),
      config_((ensure_schema(db), read_index_config(db))),
      writer_(db),
      find_content_(db, "SELECT clip_id FROM clips WHERE sha256 = ?", true),
      find_size_(db, "SELECT 1 FROM clips WHERE byte_size = ? LIMIT 1", true),
      next_clip_id_(db, "SELECT coalesce(max(clip_id), 0) + 1 FROM clips", true) {}

ClipOptions Ingester::clip_options(const IngestOptions& options) const {
    ClipOptions clip;
    clip.up = options.up;
    clip.role_overrides = options.roles;
    clip.index = config_;
    clip.limits = options.limits;
    return clip;
}

bool Ingester::size_imported(std::uint64_t byte_size) {
    find_size_.bind(1, static_cast<std::int64_t>(byte_size));
    const bool found = find_size_.step();
    find_size_.reset();
    return found;
}

std::int64_t Ingester::clip_with_content(const std::string& sha256) {
    find_content_.bind_text(1, sha256);
    const std::int64_t id = find_content_.step() ? find_content_.column_int64(0) : 0;
    find_content_.reset();
    return id;
}

#ifndef POSESKETCH_NO_FILE_ACCESS
IngestResult Ingester::ingest_file(const std::string& path, const IngestOptions& options) {
    const ClipOptions clip = clip_options(options);
    return ingest(path, options, [&](const ContentHashCheck& content_hash, EncodedClipSink& sink) {
        std::error_code error;
        const auto size = std::filesystem::file_size(path, error);
        // An unreadable file fails in FileSource below, with its reason.
        if (!error && size_imported(size) && !content_hash(sha256_of_file(path))) return;
        FileSource source(path);
        process_clip(source, path, clip, sink);
    });
}
#endif

IngestResult Ingester::ingest(const std::string& path, const IngestOptions& options, const ClipProducer& producer) {
    ClipIdentity identity;
    identity.name = options.name.empty() ? clip_name_for_path(path) : options.name;
    identity.source_path = path;

    IngestResult skipped;
    bool skip = false;
    std::unique_ptr<Transaction> transaction;
    try {
        identity.role_overrides_json = role_overrides_to_json(options.roles);
        transaction = std::make_unique<Transaction>(db_, "posesketch_clip");
    } catch (const std::exception& e) {
        throw IngestError(with_path(path, e.what()));
    }
    // Every way out but commit() rolls the clip back.
    try {
        next_clip_id_.step();
        identity.clip_id = next_clip_id_.column_int64(0);
        next_clip_id_.reset();
        writer_.start(identity);

        CheckedSink sink(writer_, options.replace, [this](const std::string& sha) { return clip_with_content(sha); });
        const ContentHashCheck content_hash = [&](const std::string& sha256) {
            const std::int64_t existing = clip_with_content(sha256);
            if (existing && !options.replace) {
                skip = true;
                skipped.clip_id = existing;
                return false;
            }
            if (existing) {
                writer_.delete_clip(existing);
                // The re-import keeps the clip's id.
                identity.clip_id = existing;
                writer_.start(identity);
            }
            sink.content_checked();
            return true;
        };
        producer(content_hash, sink);
        if (skip) return skipped;
        if (!sink.ended) throw std::logic_error("the clip's events ended before end_clip");
        transaction->commit();
        sink.result.clip_id = identity.clip_id;
        return sink.result;
    } catch (const AlreadyImported& found) {
        skipped.clip_id = found.clip_id;
        return skipped;
    } catch (const BvhError& e) {
        transaction->rollback();
        throw IngestError(e.what());
    } catch (const std::exception& e) {
        transaction->rollback();
        throw IngestError(with_path(path, e.what()));
    }
}

}  // namespace posesketch
