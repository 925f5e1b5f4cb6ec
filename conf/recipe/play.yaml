# Play a ScienceWorld episode yourself in a terminal UI, recorded as agent=human's
# episode (the recipe plays as agent=human whatever agent/ says).
_target_: recipes.play.play
_partial_: true
