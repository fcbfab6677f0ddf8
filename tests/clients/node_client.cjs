// The client test's work (run_client_test.sh) from Node, through
// better-sqlite3 or libsql (embedded, better-sqlite3's API), as their users
// write it.
//
//   node node_client.cjs NODE_MODULES better-sqlite3|libsql EXTENSION DB CLIP SEARCH_SQL
const fs = require("fs");
const path = require("path");

const [nodeModules, pkg, extension, dbPath, clip, searchFile] = process.argv.slice(2);
const Database = require(path.join(nodeModules, pkg));
const db = new Database(dbPath);
db.loadExtension(extension);

// raw(): rows as arrays (libsql's row objects also carry a _metadata field).
const one = (sql, ...params) => db.prepare(sql).raw().get(...params)[0];
console.log("sqlite " + one("SELECT sqlite_version()"));
const clipId = one("SELECT bvh_import(?)", clip);
console.log("imported " + clipId);
db.exec("CREATE TABLE takes(clip_id INTEGER PRIMARY KEY, project TEXT)");
db.prepare("INSERT INTO takes VALUES (?, 'greetings')").run(clipId);
for (const row of db.prepare(fs.readFileSync(searchFile, "utf8")).raw().all())
  console.log(row.join("|"));
try {
  db.prepare("SELECT * FROM sketch_search(?)").all('{"wing": [0, 1]}');
  console.log("no error for a sketch with an unknown joint");
} catch (e) {
  console.log("error: " + e.message.slice(e.message.indexOf("sketch_search:")));
}
db.close();
