"""The client test's work (run_client_test.sh) from Python, through the
standard library's sqlite3 module or apsw, as their users write it.

    python_client.py sqlite3|apsw EXTENSION DB CLIP SEARCH_SQL
"""
import sys

module, extension, db_path, clip, search_file = sys.argv[1:]
search = open(search_file).read()
BAD_SKETCH = '{"wing": [0, 1]}'

if module == "sqlite3":
    import sqlite3

    con = sqlite3.connect(db_path)
    # A Python built without extension loading has no such method: see the README.
    con.enable_load_extension(True)
    con.load_extension(extension)
    con.enable_load_extension(False)
    execute = con.execute
    commit = con.commit
    Error = sqlite3.Error
else:
    import apsw

    con = apsw.Connection(db_path)
    # apsw 3.40 (Debian 12) has only these names; later ones also have
    # enable_load_extension and load_extension.
    con.enableloadextension(True)
    con.loadextension(extension)
    con.enableloadextension(False)
    execute = con.cursor().execute
    commit = lambda: None  # apsw leaves SQLite in autocommit
    Error = apsw.Error

print("sqlite", execute("SELECT sqlite_version()").fetchall()[0][0])
(clip_id,) = execute("SELECT bvh_import(?)", (clip,)).fetchall()[0]
print("imported", clip_id)
execute("CREATE TABLE takes(clip_id INTEGER PRIMARY KEY, project TEXT)")
execute("INSERT INTO takes VALUES (?, 'greetings')", (clip_id,))
commit()
for row in execute(search):
    print("|".join(str(value) for value in row))
try:
    execute("SELECT * FROM sketch_search(?)", (BAD_SKETCH,)).fetchall()
    print("no error for a sketch with an unknown joint")
except Error as e:
    message = str(e)
    print("error:", message[message.find("sketch_search:"):])
