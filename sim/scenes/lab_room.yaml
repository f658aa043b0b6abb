# A 7 m by 5 m lab (cork-board walls) with clutter: a bench, chairs, a couch, a fridge, a sink, a bag, a plant, a TV.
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
  - {image: wallpaper_photos/EveningGlow.jpg, from_m: [6.99, 1.0], to_m: [6.99, 3.5], bottom_m: 1.2, height_m: 1.3}
  - {image: wallpaper_photos/Autumn.jpg, from_m: [5.5, 4.99], to_m: [3.5, 4.99], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/BytheWater.jpg, from_m: [2.5, 4.99], to_m: [0.5, 4.99], bottom_m: 1.2, height_m: 1.2}
  - {image: wallpaper_photos/FallenLeaf.jpg, from_m: [0.01, 3.8], to_m: [0.01, 1.2], bottom_m: 1.2, height_m: 1.3}
objects:
  - {class: dining table, position_m: [2.0, 0.6], size_m: [1.6, 0.8, 0.75]}
  - {class: chair, position_m: [1.6, 1.4], yaw_deg: 10, size_m: [0.5, 0.5, 0.9]}
  - {class: chair, position_m: [2.5, 1.45], yaw_deg: -15, size_m: [0.5, 0.5, 0.9]}
  - {class: refrigerator, position_m: [6.55, 4.5], size_m: [0.7, 0.7, 1.8]}
  - {class: couch, position_m: [3.5, 4.45], size_m: [2.0, 0.9, 0.85]}
  - {class: backpack, position_m: [5.2, 0.3], size_m: [0.35, 0.25, 0.5]}
  - {class: sink, position_m: [6.0, 0.3], size_m: [0.6, 0.5, 0.9]}
  - {class: potted plant, position_m: [0.35, 4.6], size_m: [0.5, 0.5, 1.2]}
  - {class: tv, position_m: [6.85, 2.25], yaw_deg: 90, bottom_m: 1.0, size_m: [1.0, 0.1, 0.6]}
  - {class: bench, position_m: [0.35, 2.5], yaw_deg: 90, size_m: [1.4, 0.45, 0.5]}
passages:
  - {name: between table and couch, from_m: [3.5, 1.1], to_m: [3.5, 3.9]}
  - {name: along the bench, from_m: [1.0, 1.8], to_m: [1.0, 3.2]}
# Two loops round the room's centre with the camera facing the walls: the drone turns while
# it moves, as a monocular survey is flown (yaw in place gives the camera no baseline).
flight:
  - {position_m: [4.07, 1.93, 1.3], yaw_deg: -45, hover_s: 2}
  - {position_m: [4.30, 2.50, 1.35], yaw_deg: 0, speed_m_s: 0.2}
  - {position_m: [4.07, 3.07, 1.40], yaw_deg: 45, speed_m_s: 0.2}
  - {position_m: [3.50, 3.30, 1.35], yaw_deg: 90, speed_m_s: 0.2}
  - {position_m: [2.93, 3.07, 1.30], yaw_deg: 135, speed_m_s: 0.2}
  - {position_m: [2.70, 2.50, 1.25], yaw_deg: 180, speed_m_s: 0.2}
  - {position_m: [2.93, 1.93, 1.20], yaw_deg: 225, speed_m_s: 0.2}
  - {position_m: [3.50, 1.70, 1.25], yaw_deg: 270, speed_m_s: 0.2}
  - {position_m: [4.07, 1.93, 1.30], yaw_deg: 315, speed_m_s: 0.2, hover_s: 1}
  - {position_m: [4.30, 2.50, 1.35], yaw_deg: 360, speed_m_s: 0.2}
  - {position_m: [4.07, 3.07, 1.40], yaw_deg: 405, speed_m_s: 0.2}
  - {position_m: [3.50, 3.30, 1.35], yaw_deg: 450, speed_m_s: 0.2}
  - {position_m: [2.93, 3.07, 1.30], yaw_deg: 495, speed_m_s: 0.2}
  - {position_m: [2.70, 2.50, 1.25], yaw_deg: 540, speed_m_s: 0.2}
  - {position_m: [2.93, 1.93, 1.20], yaw_deg: 585, speed_m_s: 0.2}
  - {position_m: [3.50, 1.70, 1.25], yaw_deg: 630, speed_m_s: 0.2}
  - {position_m: [4.07, 1.93, 1.30], yaw_deg: 675, speed_m_s: 0.2}
