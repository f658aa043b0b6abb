# A 7 m by 5 m lab (cork-board walls) with clutter: a bench, chairs, a table, a couch, a fridge, plants, a TV.
# Each object's photo is a labelled crop of its class that the detector names when the crop is
# seen alone, face on (the chairs are alike); the fridge's is named only in its kitchen.
name: lab_room
floor_m: [[0, 0], [7, 0], [7, 5], [0, 5]]
floor: {texture: gimp_patterns/stone33.png, tile_m: 1.2}
ceiling_height_m: 2.8
ceiling: {texture: gimp_patterns/paper.png, tile_m: 1.2, shade: 1.1}
walls:
  - {polyline_m: [[0, 0], [7, 0], [7, 5], [0, 5], [0, 0]], texture: gimp_patterns/corkboard.png, tile_m: 0.5}
posters:
  - {image: wallpaper_photos/ColorfulCups.jpg, from_m: [1.0, 0.01], to_m: [3.0, 0.01], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/Path.jpg, from_m: [4.0, 0.01], to_m: [6.0, 0.01], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/EveningGlow.jpg, from_m: [6.99, 1.5], to_m: [6.99, 3.5], bottom_m: 1.2, height_m: 1.3}
  - {image: wallpaper_photos/Autumn.jpg, from_m: [5.5, 4.99], to_m: [3.5, 4.99], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/BytheWater.jpg, from_m: [2.5, 4.99], to_m: [0.5, 4.99], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/FallenLeaf.jpg, from_m: [0.01, 3.8], to_m: [0.01, 1.2], bottom_m: 1.2, height_m: 1.3}
objects:
  - {class: dining table, position_m: [2.0, 0.6], size_m: [1.6, 0.8, 0.75], photo_of: 2007_000121.jpg}
  - {class: chair, position_m: [0.9, 0.65], yaw_deg: 10, size_m: [0.5, 0.5, 0.9], photo_of: 000000374628.jpg}
  - {class: chair, position_m: [3.1, 0.65], yaw_deg: -15, size_m: [0.5, 0.5, 0.9], photo_of: 000000374628.jpg}
  - {class: refrigerator, position_m: [6.55, 4.5], size_m: [0.7, 0.7, 1.8], photo_of: 000000574769.jpg}
  - {class: couch, position_m: [3.5, 4.45], size_m: [2.0, 0.9, 0.85], photo_of: 2007_000363.jpg}
  - {class: potted plant, position_m: [5.2, 0.3], size_m: [0.4, 0.4, 1.0], photo_of: 2007_000068.jpg}
  - {class: chair, position_m: [6.0, 0.35], yaw_deg: 5, size_m: [0.5, 0.5, 0.9], photo_of: 000000374628.jpg}
  - {class: potted plant, position_m: [0.35, 4.6], size_m: [0.5, 0.5, 1.2], photo_of: 2007_000187.jpg}
  - {class: tv, position_m: [6.85, 0.9], yaw_deg: 90, bottom_m: 1.0, size_m: [1.0, 0.1, 0.6], photo_of: 2007_000187.jpg}
  - {class: bench, position_m: [0.35, 2.5], yaw_deg: 90, size_m: [1.4, 0.45, 0.5]}
# A walking line across the gap it measures: the table's north face to the couch's south face.
passages:
  - {name: between table and couch, from_m: [2.6, 2.5], to_m: [4.4, 2.5]}
# A lap of an ellipse round the room facing its centre, so that the camera looks across the room
# at the furniture along the far walls, then the same lap the other way round: the drone moves
# sideways one way and then the other, which tells the telemetry's velocity bias from the scale.
# Last, it turns toward the west wall and the table's west end: from the laps the furniture there
# is seen only across the room, 4.5 m off, and the chair at the table's end behind the table.
flight:
  - {position_m: [3.50, 1.60, 1.10], yaw_deg: -270, hover_s: 2}
  - {position_m: [4.77, 1.86, 1.00], yaw_deg: -225, speed_m_s: 0.35}
  - {position_m: [5.30, 2.50, 1.10], yaw_deg: -180, speed_m_s: 0.35}
  - {position_m: [4.77, 3.14, 1.20], yaw_deg: -135, speed_m_s: 0.35}
  - {position_m: [3.50, 3.40, 1.10], yaw_deg: -90, speed_m_s: 0.35}
  - {position_m: [2.23, 3.14, 1.00], yaw_deg: -45, speed_m_s: 0.35}
  - {position_m: [1.70, 2.50, 1.10], yaw_deg: 0, speed_m_s: 0.35}
  - {position_m: [2.23, 1.86, 1.20], yaw_deg: 45, speed_m_s: 0.35}
  - {position_m: [3.50, 1.60, 1.10], yaw_deg: 90, speed_m_s: 0.35, hover_s: 1}
  - {position_m: [2.23, 1.86, 1.20], yaw_deg: 45, speed_m_s: 0.35}
  - {position_m: [1.70, 2.50, 1.10], yaw_deg: 0, speed_m_s: 0.35}
  - {position_m: [2.23, 3.14, 1.00], yaw_deg: -45, speed_m_s: 0.35}
  - {position_m: [3.50, 3.40, 1.10], yaw_deg: -90, speed_m_s: 0.35}
  - {position_m: [4.77, 3.14, 1.20], yaw_deg: -135, speed_m_s: 0.35}
  - {position_m: [5.30, 2.50, 1.10], yaw_deg: -180, speed_m_s: 0.35}
  - {position_m: [4.77, 1.86, 1.00], yaw_deg: -225, speed_m_s: 0.35}
  - {position_m: [3.50, 1.60, 1.10], yaw_deg: -270, speed_m_s: 0.35}
  - {position_m: [2.80, 2.20, 1.10], yaw_deg: 150, speed_m_s: 0.3}
  - {position_m: [2.00, 2.40, 1.10], yaw_deg: 200, speed_m_s: 0.3}
  - {position_m: [2.20, 1.90, 1.10], yaw_deg: 240, speed_m_s: 0.25, hover_s: 1}
