#include "index_images.h"

#include <atomic>
#include <string>

#include "index/segment_index_image.h"
#include "segment_index_cache.h"
#include "sql_text.h"
#include "statement.h"

namespace posesketch {

namespace {

std::atomic<std::uint64_t> image_loads{0}, images_rejected{0};

}  // namespace

bool index_images_current(sqlite3* db) {
    Statement query(db, sql::kIndexImagesCurrent);
    const bool current = query.step() && query.column_int64(0) == 1;
    query.reset();
    return current;
}

void store_index_image(sqlite3* db, std::int64_t clip_id, const std::string& image) {
    Statement insert(db, sql::kInsertIndexImage);
    insert.bind(1, clip_id).bind_static_blob(2, image.data(), image.size());
    insert.run();
}

void write_index_images(sqlite3* db, const SegmentIndex& index) {
    for (std::uint32_t clip = 0; clip < index.clip_count(); ++clip)
        store_index_image(db, index.clip_id(clip), encode_clip_image(index, clip));
}

void rewrite_index_images(sqlite3* db) {
    exec_sql(db, sql::kDeleteIndexImages);
    write_index_images(db, *load_segment_index(db));
    mark_index_images_current(db);
}

void mark_index_images_current(sqlite3* db) { exec_sql(db, sql::kMarkIndexImagesCurrent); }

std::shared_ptr<const SegmentIndex> load_index_from_images(sqlite3* db) {
    if (!index_images_current(db)) return nullptr;
    SegmentIndexImageReader reader;
    {
        Statement size(db, sql::kIndexImagesSize);
        if (size.step() && size.column_int64(0) >= 0 && size.column_int64(1) >= 0)
            reader.reserve(static_cast<std::size_t>(size.column_int64(0)), static_cast<std::size_t>(size.column_int64(1)));
        size.reset();
    }
    Statement images(db, sql::kAllIndexImages);
    try {
        while (images.step()) {
            const std::int64_t clip_id = images.column_int64(0);
            if (sqlite3_column_type(images.get(), 1) != SQLITE_BLOB)
                throw BadIndexImage("index image of clip " + std::to_string(clip_id) + " is not a blob");
            const void* bytes = images.column_blob(1);  // before its size, as SQLite asks
            reader.add(clip_id, bytes, images.column_bytes(1));
        }
    } catch (const BadIndexImage&) {
        images.reset();
        images_rejected.fetch_add(1, std::memory_order_relaxed);
        return nullptr;
    }
    image_loads.fetch_add(1, std::memory_order_relaxed);
    return reader.finish();
}

std::uint64_t index_image_loads() { return image_loads.load(std::memory_order_relaxed); }
std::uint64_t index_images_rejected() { return images_rejected.load(std::memory_order_relaxed); }

}  // namespace posesketch
