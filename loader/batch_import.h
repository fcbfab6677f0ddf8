// Imports a list of files into one database: each file through Ingester (the
// code behind bvh_import), in list order, so that the tables come out the same
// for the same files whatever the number of parser threads. With parser
// threads, each file is parsed and encoded on one of them and streamed to this
// thread through a ClipQueue; only this thread touches the database.
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "ingest.h"

namespace posesketch {

struct BatchTotals {
    long imported = 0;
    long skipped = 0;
    long failed = 0;
    long frames = 0;    // of the clips imported
    long warnings = 0;  // of the clips imported

    BatchTotals& operator+=(const BatchTotals& o) {
        imported += o.imported;
        skipped += o.skipped;
        failed += o.failed;
        frames += o.frames;
        warnings += o.warnings;
        return *this;
    }
};

struct BatchCallbacks {
    // A file's outcome, in list order. error is empty unless it failed.
    std::function<void(const std::string& path, const IngestResult* result, const std::string& error)> file_done;
    // Now and then during a file: frames written so far in this run.
    std::function<void(long files_done, long frames)> progress;
};

// jobs: parser threads; 0 parses on this thread.
BatchTotals import_files(Ingester& ingester, sqlite3* db, const std::vector<std::string>& files,
                         const IngestOptions& options, int jobs, const BatchCallbacks& callbacks);

}  // namespace posesketch
