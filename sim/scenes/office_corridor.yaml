# An office corridor, 12 m by 2.2 m: chairs against the wall, a table, a waste bin and a plant.
# Textures are under the shared data's textures/ folder; each object's photo is a labelled
# detection photo of its class that the detector names when the photo is seen alone, face on.
name: office_corridor
floor_m: [[0, 0], [12, 0], [12, 2.2], [0, 2.2]]
floor: {texture: gimp_patterns/parque1.png, tile_m: 0.6}
ceiling_height_m: 2.6
ceiling: {texture: gimp_patterns/paper.png, tile_m: 1.2, shade: 1.1}
walls:
  - {polyline_m: [[0, 0], [12, 0], [12, 2.2], [0, 2.2], [0, 0]], texture: gimp_patterns/crinklepaper.png, tile_m: 0.9}
posters:
  - {image: wallpaper_photos/Autumn.jpg, from_m: [1.0, 0.01], to_m: [2.6, 0.01], bottom_m: 1.0, height_m: 1.0}
  - {image: wallpaper_photos/BytheWater.jpg, from_m: [4.8, 0.01], to_m: [6.4, 0.01], bottom_m: 1.1, height_m: 1.0}
  - {image: wallpaper_photos/ColorfulCups.jpg, from_m: [8.0, 0.01], to_m: [9.6, 0.01], bottom_m: 1.0, height_m: 1.0}
  - {image: wallpaper_photos/EveningGlow.jpg, from_m: [10.8, 2.19], to_m: [9.2, 2.19], bottom_m: 1.0, height_m: 1.0}
  - {image: wallpaper_photos/FallenLeaf.jpg, from_m: [7.4, 2.19], to_m: [5.8, 2.19], bottom_m: 1.1, height_m: 1.0}
  - {image: wallpaper_photos/Path.jpg, from_m: [3.6, 2.19], to_m: [2.0, 2.19], bottom_m: 1.0, height_m: 1.0}
  - {image: wallpaper_photos/Autumn.jpg, from_m: [11.99, 0.4], to_m: [11.99, 1.8], bottom_m: 0.9, height_m: 0.9}
  - {image: wallpaper_photos/Path.jpg, from_m: [0.01, 1.8], to_m: [0.01, 0.4], bottom_m: 0.9, height_m: 0.9}
objects:
  - {class: chair, position_m: [3.0, 0.35], yaw_deg: 0, size_m: [0.5, 0.5, 0.9], photo_of: 000000374628.jpg}
  - {class: chair, position_m: [3.7, 0.35], yaw_deg: 5, size_m: [0.5, 0.5, 0.9], photo_of: 2007_000250.jpg}
  - {class: dining table, position_m: [6.0, 1.8], yaw_deg: 0, size_m: [1.2, 0.7, 0.75], photo_of: 2007_001288.jpg}
  - {class: waste bin, position_m: [8.5, 0.25], size_m: [0.35, 0.35, 0.6], photo: gimp_patterns/leather.png}
  - {class: potted plant, position_m: [10.3, 1.85], size_m: [0.5, 0.5, 1.1], photo_of: 2007_000187.jpg}
passages:
  - {name: corridor, from_m: [0.5, 1.1], to_m: [11.5, 1.1]}
# At the end the drone turns round in an arc, moving while it turns (a monocular survey
# loses its baseline when it yaws in place).
flight:
  - {position_m: [0.7, 1.1, 1.2], yaw_deg: 0, hover_s: 2}
  - {position_m: [6.0, 1.0, 1.3], yaw_deg: 0, speed_m_s: 0.4}
  - {position_m: [10.2, 0.7, 1.2], yaw_deg: 0, speed_m_s: 0.4}
  - {position_m: [10.9, 1.0, 1.25], yaw_deg: 60, speed_m_s: 0.25}
  - {position_m: [11.0, 1.5, 1.3], yaw_deg: 120, speed_m_s: 0.25}
  - {position_m: [10.4, 1.7, 1.25], yaw_deg: 180, speed_m_s: 0.25}
  - {position_m: [6.0, 1.3, 1.3], yaw_deg: 180, speed_m_s: 0.4}
  - {position_m: [1.2, 1.2, 1.2], yaw_deg: 180, speed_m_s: 0.4, hover_s: 1}
