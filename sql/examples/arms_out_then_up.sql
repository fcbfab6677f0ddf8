-- A motion: both arms straight out to the sides, then raised over the head
-- within a second (sketch_sequence: the second drawing's best frame 0 to 1 s
-- after the first's).
-- Run on a posesketch database with the extension loaded, e.g.
--   sqlite3 out/demo/demo.db -cmd '.load build/posesketch' < sql/examples/arms_out_then_up.sql
.mode box
SELECT s.rank, c.name AS clip, s.start_frame || '-' || s.end_frame AS frames, s.frames AS best_frames,
       printf('%.2f', s.duration_s) AS seconds, s.matched_parts, printf('%.1f', s.score) AS score
FROM sketch_sequence(json_array(
    json('{"head":[0,175], "neck":[0,150], "pelvis":[0,100],
           "left_shoulder":[15,145], "left_elbow":[45,145], "left_wrist":[75,145],
           "right_shoulder":[-15,145], "right_elbow":[-45,145], "right_wrist":[-75,145],
           "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
           "right_hip":[-10,95], "right_knee":[-11,52], "right_ankle":[-12,8]}'),
    json('{"head":[0,175], "neck":[0,150], "pelvis":[0,100],
           "left_shoulder":[15,145], "left_elbow":[22,175], "left_wrist":[26,205],
           "right_shoulder":[-15,145], "right_elbow":[-22,175], "right_wrist":[-26,205],
           "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
           "right_hip":[-10,95], "right_knee":[-11,52], "right_ankle":[-12,8]}')),
  '{"limit": 5, "max_gap_s": 1.0}') AS s
JOIN clips AS c USING (clip_id)
ORDER BY s.rank;
