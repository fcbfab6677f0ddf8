-- Segments by horizontal x vertical cell, per bone: the paper's Table 3 (it
-- found the right upper arm mostly in (2, 1), back-right and down, and the
-- right forearm mostly in horizontal cells 0 and 3, in front).
-- Segments are cut per part, so a bone is counted once per segment of its
-- part, with its own two cells read from the part key: the first bone of a
-- part holds the two high cells, the second the two low ones.
-- Columns h0..h3 are the 90-degree horizontal cells (0 front-left, 1 back-left,
-- 2 back-right, 3 front-right); "h4+" collects higher cells, which with 90°
-- cells is the polar cell (index built with polar_cap_deg > 0).
-- Vertical cell v: 0 up, 1 down with 90° cells.
-- Plain SQL over the schema; the extension need not be loaded.
-- Usage: sqlite3 -header -column corpus.db < sql/stats_bone_cells.sql
WITH bone_cells AS (
  SELECT b.bone,
         CASE WHEN b.bone % 2 = 0 THEN s.key >> 27 ELSE (s.key >> 9) & 511 END AS h,
         CASE WHEN b.bone % 2 = 0 THEN (s.key >> 18) & 511 ELSE s.key & 511 END AS v
  FROM segments AS s
  JOIN bones AS b ON b.part = s.part
),
per_bone AS (
  SELECT bone, count(*) AS segments FROM bone_cells GROUP BY bone
)
SELECT b.name                                   AS bone,
       c.v                                      AS v,
       sum(c.h = 0)                             AS h0,
       sum(c.h = 1)                             AS h1,
       sum(c.h = 2)                             AS h2,
       sum(c.h = 3)                             AS h3,
       sum(c.h >= 4)                            AS "h4+",
       count(*)                                 AS segments,
       round(100.0 * count(*) / t.segments, 1)  AS percent_of_bone
FROM bone_cells AS c
JOIN bones AS b USING (bone)
JOIN per_bone AS t USING (bone)
GROUP BY c.bone, c.v
ORDER BY c.bone, c.v;
