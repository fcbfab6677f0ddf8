-- Segments per key, per part: the paper's Table 2 (it found about 15 to 20
-- indexed poses per key on average and up to about 200).
-- Plain SQL over the schema; the extension need not be loaded.
-- Usage: sqlite3 -header -column corpus.db < sql/stats_segments_per_key.sql
WITH per_key AS (
  SELECT part, key, count(*) AS segments
  FROM segments
  GROUP BY part, key
),
ranked AS (
  SELECT part, key, segments,
         row_number() OVER (PARTITION BY part ORDER BY segments DESC, key) AS rank
  FROM per_key
)
SELECT p.name                       AS part,
       count(*)                     AS keys_used,
       sum(r.segments)              AS segments,
       round(avg(r.segments), 1)    AS mean_per_key,
       max(r.segments)              AS max_per_key,
       (SELECT printf('%d,%d,%d,%d', t.key >> 27, (t.key >> 18) & 511, (t.key >> 9) & 511, t.key & 511)
        FROM ranked AS t WHERE t.part = r.part AND t.rank = 1) AS most_common_key
FROM ranked AS r
JOIN parts AS p USING (part)
GROUP BY r.part
ORDER BY r.part;
