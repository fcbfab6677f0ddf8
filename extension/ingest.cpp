#include "ingest.h"

#include <filesystem>

#include "base/sha256.h"
#include "database.h"
#include "index_images.h"
#include "json/json_input.h"
#include "sql_text.h"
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

RoleOverrides read_role_overrides(const std::string& json_text) {
    if (json_text.find_first_not_of(" \t\r\n") == std::string::npos) return {};
    const nlohmann::json doc = read_json_input(json_text, "role overrides");
    // parse_role_overrides would quote an unknown role whole, and a key may
    // be of any size: those are refused here, with an excerpt.
    if (doc.is_object())
        for (const auto& [key, value] : doc.items())
            if (!role_from_name(key)) {
                std::string roles;
                for (int r = 0; r < kRoleCount; ++r) roles += std::string(r ? ", " : "") + role_name(static_cast<Role>(r));
                throw std::invalid_argument("role overrides: unknown role " + quoted_excerpt(key) + " (roles are " +
                                            roles + ")");
            }
    return parse_role_overrides(json_text);
}

std::string blob_display_name(const std::string& name) { return "BLOB " + quoted_excerpt(name); }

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
      find_content_(db, sql::kClipWithContent, true),
      find_size_(db, sql::kAnyClipOfByteSize, true),
      next_clip_id_(db, sql::kNextClipId, true),
      describe_clip_(db, sql::kDescribeClip, true) {}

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

ExistingClip Ingester::describe_clip(std::int64_t clip_id) {
    ExistingClip clip;
    describe_clip_.bind(1, clip_id);
    if (describe_clip_.step()) {
        clip.name = describe_clip_.column_text(0);
        clip.source_path = describe_clip_.column_text(1);
        clip.up = up_axis_from_name(describe_clip_.column_text(2)).value_or(UpAxis::y);
        clip.role_overrides_json = describe_clip_.column_text(3);
    }
    describe_clip_.reset();
    return clip;
}

#ifndef POSESKETCH_NO_FILE_ACCESS
IngestResult Ingester::ingest_file(const std::string& path, const IngestOptions& options) {
    const ClipOptions clip = clip_options(options);
    return ingest(path, options, [&](const ContentHashCheck& content_hash, EncodedClipSink& sink) {
        // Opened first: anything but a regular file is refused before a byte is read.
        FileSource source(path);
        if (size_imported(source.size()) && !content_hash(sha256_of_file(path))) return;
        process_clip(source, path, clip, sink);
    });
}
#endif

IngestResult Ingester::ingest_bytes(std::string_view bvh, const IngestOptions& options) {
    if (options.name.empty())
        throw IngestError("BVH text given as bytes needs a clip name (the \"name\" option)");
    const ClipOptions clip = clip_options(options);
    const std::string display = blob_display_name(options.name);
    return ingest_clip(display, std::string(), options,
                       [&](const ContentHashCheck& content_hash, EncodedClipSink& sink) {
                           if (size_imported(bvh.size())) {
                               Sha256 sha;
                               sha.update(bvh.data(), bvh.size());
                               if (!content_hash(sha.hex_digest())) return;
                           }
                           MemorySource source(bvh);
                           process_clip(source, display, clip, sink);
                       });
}

IngestResult Ingester::ingest(const std::string& path, const IngestOptions& options, const ClipProducer& producer) {
    return ingest_clip(path, path, options, producer);
}

IngestResult Ingester::ingest_clip(const std::string& path, const std::string& source_path,
                                   const IngestOptions& options, const ClipProducer& producer) {
    ClipIdentity identity;
    identity.name = options.name.empty() ? clip_name_for_path(path) : options.name;
    identity.source_path = source_path;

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
        // Keys are made with the settings read when this Ingester began; a
        // re-index committed since (by another connection) would leave this
        // clip keyed otherwise than the rest.
        if (read_index_config(db_) != config_)
            throw std::runtime_error("the index settings changed during the import (a re-index ran meanwhile); "
                                     "import the file again");
        // Read under the write lock, before this clip changes anything
        // (index_images.h).
        const bool images_current = index_images_current(db_);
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
        if (skip) {
            skipped.existing = describe_clip(skipped.clip_id);
            return skipped;
        }
        if (!sink.ended) throw std::logic_error("the clip's events ended before end_clip");
        // The writer wrote this clip's image and removed a replaced one's.
        if (images_current)
            mark_index_images_current(db_);
        else
            rewrite_index_images(db_);
        transaction->commit();
        sink.result.clip_id = identity.clip_id;
        return sink.result;
    } catch (const AlreadyImported& found) {
        skipped.clip_id = found.clip_id;
        skipped.existing = describe_clip(found.clip_id);
        return skipped;
    } catch (const BvhError& e) {
        transaction->rollback();
        throw IngestError(e.what());
    } catch (const std::bad_alloc&) {
        transaction->rollback();
        throw;  // SQLITE_NOMEM to SQL (sql_translation.h), not an error of this file
    } catch (const std::exception& e) {
        transaction->rollback();
        throw IngestError(with_path(path, e.what()));
    }
}

}  // namespace posesketch
