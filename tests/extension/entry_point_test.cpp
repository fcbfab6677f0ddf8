// posesketch.so's entry point as an SQLite older than the extension needs
// would call it: the library is refused with a message, before any routine
// past the end of its API table could be called.
#include <cstdlib>
#include <filesystem>
#include <string>

#include <dlfcn.h>
#include <sqlite3ext.h>

#include <gtest/gtest.h>

#include "test_data.h"

namespace posesketch {
namespace {

namespace fs = std::filesystem;

using InitFunction = int (*)(sqlite3*, char**, const sqlite3_api_routines*);

const char* old_libversion() { return "3.37.2"; }
int old_libversion_number() { return 3037002; }

TEST(EntryPoint, RefusesAnSqliteOlderThanItsApi) {
    const char* env = std::getenv("POSESKETCH_EXTENSION");
    const fs::path extension = env ? fs::path(env) : testing::extension_path();
    void* module = dlopen(extension.c_str(), RTLD_NOW | RTLD_LOCAL);
    ASSERT_NE(module, nullptr) << dlerror();
    const auto init = reinterpret_cast<InitFunction>(dlsym(module, "sqlite3_posesketch_init"));
    ASSERT_NE(init, nullptr) << dlerror();

    // SQLite 3.37's table: every routine of 3.38 and later is missing (null
    // here, past the end there); only what the refusal needs is filled in.
    sqlite3_api_routines api{};
    api.libversion = old_libversion;
    api.libversion_number = old_libversion_number;
    api.mprintf = sqlite3_mprintf;
    char* message = nullptr;
    EXPECT_EQ(init(nullptr, &message, &api), SQLITE_ERROR);
    ASSERT_NE(message, nullptr);
    EXPECT_STREQ(message, "posesketch needs SQLite 3.38.0 or later; this program runs SQLite 3.37.2");
    sqlite3_free(message);
    dlclose(module);
}

}  // namespace
}  // namespace posesketch
