material: granite
