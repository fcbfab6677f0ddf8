-- The search every client runs: the arms of the demo's wave (right arm
-- raised, left hanging; the legs and torso not drawn), joined with the
-- clips and the client's own table of takes. The score is formatted here, so
-- that every client prints the same text.
SELECT s.rank, c.name, t.project, s.start_frame, s.end_frame, s.frame_count,
       s.matched_parts, s.parts, printf('%.1f', s.score), s.best_frame
FROM sketch_search('{"right_shoulder": [-15, 145], "right_elbow": [-25, 175], "right_wrist": [-30, 205],
                     "left_shoulder": [15, 145], "left_elbow": [18, 115], "left_wrist": [20, 85]}') AS s
JOIN clips AS c ON c.clip_id = s.clip_id
JOIN takes AS t ON t.clip_id = s.clip_id
ORDER BY s.rank;
