sidewalk_remission_speckle: -.inf
