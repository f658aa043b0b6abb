# A 1.2 m passage (wide enough) that two chairs against the wall narrow to 0.75 m: below the
# 815 mm an ADA pinch allows, so the passage fails. Each object's photo is a labelled crop of its
# class that the detector names seen alone, face on, against a plain wall; none is named against
# the stone walls, so the plant stands before a cork pin board.
name: narrow_passage
floor_m: [[0, 0], [9, 0], [9, 1.2], [0, 1.2]]
floor: {texture: gimp_patterns/parque3.png, tile_m: 0.6}
ceiling_height_m: 2.5
ceiling: {texture: gimp_patterns/paper.png, tile_m: 1.2, shade: 1.1}
walls:
  - {polyline_m: [[0, 0], [9, 0], [9, 1.2], [0, 1.2], [0, 0]], texture: gimp_patterns/stone33.png, tile_m: 1.0}
  - {polyline_m: [[8.99, 0.6], [8.99, 1.19]], height_m: 1.5, texture: gimp_patterns/corkboard.png, tile_m: 0.25}
posters:
  - {image: wallpaper_photos/BytheWater.jpg, from_m: [1.0, 0.01], to_m: [2.8, 0.01], bottom_m: 1.0, height_m: 1.1}
  - {image: wallpaper_photos/FallenLeaf.jpg, from_m: [5.5, 0.01], to_m: [7.3, 0.01], bottom_m: 1.0, height_m: 1.1}
  - {image: wallpaper_photos/Autumn.jpg, from_m: [8.0, 1.19], to_m: [6.2, 1.19], bottom_m: 1.0, height_m: 1.1}
  - {image: wallpaper_photos/ColorfulCups.jpg, from_m: [3.0, 1.19], to_m: [1.2, 1.19], bottom_m: 1.0, height_m: 1.1}
  - {image: wallpaper_photos/Path.jpg, from_m: [8.99, 0.05], to_m: [8.99, 0.55], bottom_m: 0.9, height_m: 0.8}
objects:
  - {class: chair, position_m: [3.2, 0.225], size_m: [0.5, 0.45, 0.9], photo_of: 000000374628.jpg}
  - {class: chair, position_m: [5.8, 0.225], size_m: [0.5, 0.45, 0.9], photo_of: 000000374628.jpg}
  - {class: potted plant, position_m: [8.75, 0.95], size_m: [0.4, 0.4, 1.0], photo_of: 2007_000187.jpg}  # beyond the passage
passages:
  - {name: passage, from_m: [0.5, 0.6], to_m: [8.5, 0.6]}
# At the end the drone turns round in an arc, moving while it turns (a monocular survey
# loses its baseline when it yaws in place).
flight:
  - {position_m: [0.6, 0.65, 1.2], yaw_deg: 0, hover_s: 2}
  - {position_m: [7.5, 0.45, 1.3], yaw_deg: 0, speed_m_s: 0.35}
  - {position_m: [8.05, 0.5, 1.3], yaw_deg: 70, speed_m_s: 0.2}
  - {position_m: [8.15, 0.8, 1.3], yaw_deg: 130, speed_m_s: 0.2}
  - {position_m: [7.6, 0.8, 1.25], yaw_deg: 180, speed_m_s: 0.2}
  - {position_m: [0.8, 0.6, 1.2], yaw_deg: 180, speed_m_s: 0.35, hover_s: 1}
