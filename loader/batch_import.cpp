#include "batch_import.h"

#include <condition_variable>
#include <filesystem>
#include <memory>
#include <mutex>
#include <set>
#include <thread>

#include "ingest/clip_queue.h"
#include "statement.h"

namespace posesketch {

namespace {

struct Tally {
    BatchTotals totals;
    const BatchCallbacks& callbacks;

    void record(const std::string& path, const IngestResult* result, const std::string& error) {
        if (!result) {
            ++totals.failed;
        } else if (result->imported) {
            ++totals.imported;
            totals.frames += result->frame_count;
            totals.warnings += static_cast<long>(result->warnings.size());
        } else {
            ++totals.skipped;
        }
        if (callbacks.file_done) callbacks.file_done(path, result, error);
        if (callbacks.progress) callbacks.progress(files_done(), totals.frames);
    }
    long files_done() const { return totals.imported + totals.skipped + totals.failed; }
};

void import_on_this_thread(Ingester& ingester, const std::vector<std::string>& files,
                           const IngestOptions& options, Tally& tally) {
    for (const std::string& path : files) {
        try {
            const IngestResult result = ingester.ingest_file(path, options);
            tally.record(path, &result, {});
        } catch (const std::exception& e) {
            tally.record(path, nullptr, e.what());
        }
    }
}

// Whether each file gets hashed before it is parsed: exactly when, at its turn,
// a clip of its size will be in the database, which is what the one-thread
// path asks the database. Sizes of earlier files in the list count as well,
// whether or not those turn out to import.
std::vector<bool> files_to_hash_first(sqlite3* db, const std::vector<std::string>& files) {
    std::set<std::uint64_t> sizes;
    Statement query(db, "SELECT DISTINCT byte_size FROM clips");
    while (query.step()) sizes.insert(static_cast<std::uint64_t>(query.column_int64(0)));
    std::vector<bool> hash_first(files.size(), false);
    for (std::size_t i = 0; i < files.size(); ++i) {
        std::error_code error;
        const auto size = std::filesystem::file_size(files[i], error);
        if (error) continue;  // fails when opened, with its reason
        hash_first[i] = !sizes.insert(size).second;
    }
    return hash_first;
}

class ParallelImport {
public:
    ParallelImport(Ingester& ingester, const std::vector<std::string>& files, const IngestOptions& options,
                   std::vector<bool> hash_first, int jobs)
        : ingester_(ingester),
          files_(files),
          options_(options),
          clip_options_(ingester.clip_options(options)),
          hash_first_(std::move(hash_first)),
          slots_(files.size()),
          // Parsers may run ahead of the writer by this many files, each
          // holding at most one queue's capacity.
          window_(static_cast<std::size_t>(jobs) + 1) {
        for (int t = 0; t < jobs; ++t) threads_.emplace_back([this] { parse_files(); });
    }

    ~ParallelImport() {
        {
            std::lock_guard<std::mutex> lock(mutex_);
            stopping_ = true;
            for (auto& slot : slots_)
                if (slot.queue) slot.queue->cancel();
        }
        changed_.notify_all();
        for (auto& t : threads_) t.join();
    }

    void write_all(Tally& tally) {
        for (std::size_t i = 0; i < files_.size(); ++i) {
            ClipQueue& queue = wait_for_queue(i);
            try {
                const IngestResult result = ingester_.ingest(
                    files_[i], options_,
                    [&](const ContentHashCheck& content_hash, EncodedClipSink& sink) { queue.replay(sink, content_hash); });
                tally.record(files_[i], &result, {});
            } catch (const std::exception& e) {
                tally.record(files_[i], nullptr, e.what());
            }
            // Whatever happened, the parser must not wait on this queue any more.
            queue.cancel();
            release(i);
        }
    }

private:
    struct Slot {
        std::unique_ptr<ClipQueue> queue;
        bool parser_done = false;
    };

    void parse_files() {
        for (;;) {
            std::size_t i;
            ClipQueue* queue;
            {
                std::unique_lock<std::mutex> lock(mutex_);
                changed_.wait(lock, [&] { return stopping_ || next_ >= files_.size() || next_ < written_ + window_; });
                if (stopping_ || next_ >= files_.size()) return;
                i = next_++;
                slots_[i].queue = std::make_unique<ClipQueue>();
                queue = slots_[i].queue.get();
            }
            changed_.notify_all();
            parse_one(i, *queue);
            {
                std::lock_guard<std::mutex> lock(mutex_);
                slots_[i].parser_done = true;
            }
            changed_.notify_all();
        }
    }

    void parse_one(std::size_t i, ClipQueue& queue) {
        const std::string& path = files_[i];
        try {
            if (hash_first_[i] && !queue.send_content_hash(sha256_of_file(path))) return;
            FileSource source(path);
            process_clip(source, path, clip_options_, queue.sink());
        } catch (const ClipQueueCancelled&) {
            // The writer gave this file up; it reports why.
        } catch (...) {
            queue.fail(std::current_exception());
        }
    }

    ClipQueue& wait_for_queue(std::size_t i) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return slots_[i].queue != nullptr; });
        return *slots_[i].queue;
    }

    void release(std::size_t i) {
        std::unique_lock<std::mutex> lock(mutex_);
        changed_.wait(lock, [&] { return slots_[i].parser_done; });
        slots_[i].queue.reset();
        written_ = i + 1;
        lock.unlock();
        changed_.notify_all();
    }

    Ingester& ingester_;
    const std::vector<std::string>& files_;
    const IngestOptions& options_;
    const ClipOptions clip_options_;
    const std::vector<bool> hash_first_;
    std::vector<Slot> slots_;
    const std::size_t window_;

    std::mutex mutex_;
    std::condition_variable changed_;
    std::size_t next_ = 0;     // the next file a parser takes
    std::size_t written_ = 0;  // files the writer is done with
    bool stopping_ = false;
    std::vector<std::thread> threads_;
};

}  // namespace

BatchTotals import_files(Ingester& ingester, sqlite3* db, const std::vector<std::string>& files,
                         const IngestOptions& options, int jobs, const BatchCallbacks& callbacks) {
    Tally tally{{}, callbacks};
    ingester.set_progress([&](long frames_in_clip) {
        if (callbacks.progress) callbacks.progress(tally.files_done(), tally.totals.frames + frames_in_clip);
    });
    struct ProgressReset {
        Ingester& ingester;
        ~ProgressReset() { ingester.set_progress(nullptr); }
    } reset{ingester};

    if (jobs <= 0) {
        import_on_this_thread(ingester, files, options, tally);
    } else {
        ParallelImport parallel(ingester, files, options, files_to_hash_first(db, files), jobs);
        parallel.write_all(tally);
    }
    return tally.totals;
}

}  // namespace posesketch
