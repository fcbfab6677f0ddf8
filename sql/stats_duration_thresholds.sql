-- Segments that survive a minimum duration, per part, for thresholds 0 to
-- 0.5 s: the paper's Figure 5. Run on an index built with the default
-- min_segment_seconds = 0, so that every segment is stored.
-- A segment of n frames lasts n x frame_time; it survives threshold t when
-- that is at least t, with the same one-part-in-10^4 slack as the index (BVH
-- files round the frame time: 3 x 0.0333333 s counts as 0.1 s), which makes
-- the counts equal to what posesketch_reindex('{"min_segment_seconds": t}')
-- keeps.
-- Plain SQL over the schema; the extension need not be loaded.
-- Usage: sqlite3 -header -column corpus.db < sql/stats_duration_thresholds.sql
WITH thresholds(seconds) AS (VALUES (0.0), (0.1), (0.2), (0.3), (0.4), (0.5)),
timed AS (
  SELECT s.part, (s.end_frame - s.start_frame + 1) * c.frame_time AS duration
  FROM segments AS s
  JOIN clips AS c USING (clip_id)
),
counts AS (
  SELECT t.seconds,
         sum(d.part = 0) AS right_arm,
         sum(d.part = 1) AS left_arm,
         sum(d.part = 2) AS right_leg,
         sum(d.part = 3) AS left_leg,
         sum(d.part = 4) AS torso,
         count(d.part)   AS total
  FROM thresholds AS t
  LEFT JOIN timed AS d ON d.duration >= t.seconds * (1 - 1e-4)
  GROUP BY t.seconds
)
SELECT printf('%.1f', seconds) AS min_seconds,
       right_arm, left_arm, right_leg, left_leg, torso, total,
       round(100.0 * total / (SELECT total FROM counts WHERE seconds = 0.0), 1) AS percent_kept
FROM counts
ORDER BY seconds;
