parking_remission_speckle: -.INF
vegetation: 0.3
