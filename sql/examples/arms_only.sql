-- Arms only (right arm raised, left hanging), joined with a table of the user's own.
-- The legs and torso are not drawn, so they are unconstrained.
--   sqlite3 out/demo/demo.db -cmd '.load build/posesketch' < sql/examples/arms_only.sql
.mode box
CREATE TEMP TABLE my_takes(clip_id INTEGER PRIMARY KEY, project TEXT);
INSERT INTO my_takes SELECT clip_id, CASE WHEN name IN ('wave', 'arms_raised') THEN 'greetings' ELSE 'other' END FROM clips;
SELECT s.rank, c.name AS clip, t.project, s.start_frame || '-' || s.end_frame AS frames, s.parts
FROM sketch_search('{"right_shoulder":[-15,145], "right_elbow":[-25,175], "right_wrist":[-30,205],
                     "left_shoulder":[15,145], "left_elbow":[18,115], "left_wrist":[20,85]}',
                   '{"limit": 5}') AS s
JOIN clips AS c USING (clip_id)
JOIN my_takes AS t ON t.clip_id = s.clip_id
WHERE t.project = 'greetings'
ORDER BY s.rank;
