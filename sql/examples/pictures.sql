-- The README's pictures, written as SVG files into docs/pictures/ (under the current directory,
-- which must have that folder): the side kick drawing of side_kick.sql, the pose it finds first
-- with the drawing laid over it, the whole side_kick clip as a strip, and the walk seen from the
-- performer's left. scripts/readme-pictures.sh runs it on the demo clips:
--   sqlite3 out/demo/demo.db -cmd '.load build/posesketch' < sql/examples/pictures.sql
.mode list
CREATE TEMP TABLE drawing(joints TEXT);
INSERT INTO drawing VALUES ('{"head":[12,170], "neck":[8,148], "pelvis":[0,100],
    "left_shoulder":[20,140], "left_elbow":[29,115], "left_wrist":[32,134],
    "right_shoulder":[-5,145], "right_elbow":[-14,120], "right_wrist":[-17,139],
    "left_hip":[10,95], "left_knee":[11,52], "left_ankle":[12,8],
    "right_hip":[-10,95], "right_knee":[-52,98], "right_ankle":[-92,104]}');
SELECT writefile('docs/pictures/side_kick_drawing.svg', sketch_svg(joints, '{"size": 200}')) FROM drawing;
SELECT writefile('docs/pictures/side_kick_found.svg',
                 pose_svg(s.clip_id, s.best_frame, json_object('size', 200, 'sketch', json(d.joints))))
FROM drawing AS d, sketch_search(d.joints) AS s WHERE s.rank = 1;
SELECT writefile('docs/pictures/side_kick_clip.svg',
                 motion_svg(clip_id, 0, frame_count - 1, '{"size": 200, "poses": 6}'))
FROM clips WHERE name = 'side_kick';
SELECT writefile('docs/pictures/walking_side.svg',
                 motion_svg(clip_id, 0, 30, '{"size": 200, "poses": 6, "view": "side"}'))
FROM clips WHERE name = 'walking';
