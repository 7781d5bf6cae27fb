foliage_remission_speckle: 0.211
grass_remission_speckle: 0.236
facade_remission_speckle: 0.075
fence_remission_speckle: 0.313
pole_remission_speckle: 0.166
vehicle_remission_speckle: 0.135
