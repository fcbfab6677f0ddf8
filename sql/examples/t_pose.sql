-- T-pose: both arms straight out to the sides.
-- Run on a posesketch database with the extension loaded, e.g.
--   sqlite3 out/demo/demo.db -cmd '.load build/posesketch' < sql/examples/t_pose.sql
-- Sketch coordinates: x to the viewer's right, y up; the figure faces the viewer,
-- so the performer's left side is drawn on the viewer's right (x > 0).
.mode box
SELECT s.rank, c.name AS clip, s.start_frame || '-' || s.end_frame AS frames,
       s.matched_parts, s.frequency, printf('%.1f', s.score) AS score, s.best_frame
FROM sketch_search('{"head":[0,175], "neck":[0,150], "pelvis":[0,100],
    "left_shoulder":[15,145], "left_elbow":[45,145], "left_wrist":[75,145],
    "right_shoulder":[-15,145], "right_elbow":[-45,145], "right_wrist":[-75,145],
    "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
    "right_hip":[-10,95], "right_knee":[-11,52], "right_ankle":[-12,8]}', '{"limit": 5}') AS s
JOIN clips AS c USING (clip_id)
ORDER BY s.rank;
