# gesture.waypoints_file names a waypoint file (docs/waypoints.md); here one that is not there.
gesture:
  waypoints_file: hand_waypoints.yaml
