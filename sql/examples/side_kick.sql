-- Side kick: the right leg out to the performer's right (the viewer's left), hands up in guard.
-- Run on a posesketch database with the extension loaded, e.g.
--   sqlite3 out/demo/demo.db -cmd '.load build/posesketch' < sql/examples/side_kick.sql
-- Sketch coordinates: x to the viewer's right, y up; the figure faces the viewer,
-- so the performer's left side is drawn on the viewer's right (x > 0).
.mode box
SELECT s.rank, c.name AS clip, s.start_frame || '-' || s.end_frame AS frames,
       s.matched_parts, s.frequency, printf('%.1f', s.score) AS score, s.best_frame
FROM sketch_search('{"head":[12,170], "neck":[8,148], "pelvis":[0,100],
    "left_shoulder":[20,140], "left_elbow":[29,115], "left_wrist":[32,134],
    "right_shoulder":[-5,145], "right_elbow":[-14,120], "right_wrist":[-17,139],
    "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
    "right_hip":[-10,95], "right_knee":[-52,98], "right_ankle":[-92,104]}', '{"limit": 5}') AS s
JOIN clips AS c USING (clip_id)
ORDER BY s.rank;
