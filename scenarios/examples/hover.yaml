# Three minutes of hover at 20 m in moderate Dryden turbulence (W20 = 30 kt) with a 3 m/s mean wind
# from the west, flown on the navigation filter: the hover box figure of docs/model.md comes from its
# log.csv (largest |pos_x|, |pos_y|, |pos_z + 20| after the first 5 s).
format_version: 1
name: hover
seed: 1
duration: 180
vehicle: ../vehicles/xcell60.yaml
initial: {altitude: 20}
wind: {mean_speed: 3.0, mean_direction: 4.71238898, turbulence_enabled: 1, w20: 15.433}
