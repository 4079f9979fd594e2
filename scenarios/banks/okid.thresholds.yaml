format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 27.257171598038372, level: 22.714309665031976, method: tail, mean: 1.1211284602370981, stddev: 1.5977453151630028, max_statistic: 21.816107823241836, crossings_at_threshold: 0, expected_per_hour: 0.07531133675235602}
  - {channel: "gyro_y", threshold: 34.16690595531887, level: 28.472421629432393, method: tail, mean: 1.1526429085516017, stddev: 1.6205007655951342, max_statistic: 29.16160805941691, crossings_at_threshold: 0, expected_per_hour: 0.0897486262146308}
  - {channel: "gyro_z", threshold: 55.377090267686704, level: 46.14757522307225, method: tail, mean: 0.9399948113800857, stddev: 1.4630446260787848, max_statistic: 47.52236148280737, crossings_at_threshold: 0, expected_per_hour: 0.032962389133759054}
  - {channel: "acc_x", threshold: 26.745402809286894, level: 22.287835674405745, method: tail, mean: 1.0986598374046221, stddev: 1.5539894573004627, max_statistic: 22.57033397157652, crossings_at_threshold: 0, expected_per_hour: 0.05993176339782342}
  - {channel: "acc_y", threshold: 38.00947333995336, level: 31.6745611166278, method: tail, mean: 1.0025005238613198, stddev: 1.5953411635012706, max_statistic: 29.336297211456642, crossings_at_threshold: 0, expected_per_hour: 0.08220201606853976}
  - {channel: "acc_z", threshold: 43.182870501311946, level: 35.98572541775996, method: tail, mean: 0.9708376864101981, stddev: 1.5392221444657714, max_statistic: 45.011594992391714, crossings_at_threshold: 1, expected_per_hour: 0.17268589405213275}
  - {channel: "mag_x", threshold: 24.776271278719133, level: 20.646892732265943, method: tail, mean: 0.9989473655862603, stddev: 1.4159508632230622, max_statistic: 20.10759237489195, crossings_at_threshold: 0, expected_per_hour: 0.10889051011560454}
  - {channel: "mag_y", threshold: 34.350351732372964, level: 28.625293110310807, method: tail, mean: 1.0130507005788223, stddev: 1.4837343448240525, max_statistic: 32.12541581764288, crossings_at_threshold: 0, expected_per_hour: 0.16743690341837633}
  - {channel: "mag_z", threshold: 22.475084645884852, level: 18.729237204904045, method: tail, mean: 0.9942062749566353, stddev: 1.4090938149314498, max_statistic: 19.418850414117664, crossings_at_threshold: 0, expected_per_hour: 0.05544880595230375}
  - {channel: "gps_x", threshold: 32.7083868082622, level: 27.256989006885167, method: tail, mean: 1.04315054365241, stddev: 1.5916363785250254, max_statistic: 26.284433635946442, crossings_at_threshold: 0, expected_per_hour: 0.19541824966900714}
  - {channel: "gps_y", threshold: 18.670918926516038, level: 15.55909910543003, method: tail, mean: 0.7755623937141105, stddev: 1.2591973601363995, max_statistic: 17.874625686967853, crossings_at_threshold: 0, expected_per_hour: 0.10722971689566364}
  - {channel: "gps_z", threshold: 51.29952270168843, level: 42.749602251407026, method: tail, mean: 1.036028836552037, stddev: 1.9204436803865927, max_statistic: 41.04829000840906, crossings_at_threshold: 0, expected_per_hour: 0.27497123029758974}
  - {channel: "gyro_x.flat", threshold: 10.66736479852921, level: 8.889470665441008, method: tail, mean: 3.663645082364775, stddev: 0.7315717688604056, max_statistic: 9.047707630053196, crossings_at_threshold: 0, expected_per_hour: 0.017390867075208618, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 6.092692291523243, level: 5.077243576269369, method: tail, mean: 2.0413266190525023, stddev: 0.4161338506875932, max_statistic: 4.866732641083704, crossings_at_threshold: 0, expected_per_hour: 0.05479255299302073, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 9.788828475278072, level: 8.157357062731727, method: tail, mean: 3.233771020116223, stddev: 0.7375467084924314, max_statistic: 9.50139142380172, crossings_at_threshold: 0, expected_per_hour: 0.013593418148285633, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 3.417935023318767, level: 2.8482791860989725, method: tail, mean: 1.2189357373484055, stddev: 0.24431140928611011, max_statistic: 2.8942547265946117, crossings_at_threshold: 0, expected_per_hour: 0.014726159503061978, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 13.591644927700836, level: 11.32637077308403, method: tail, mean: 5.012320577357076, stddev: 1.0430870361396882, max_statistic: 11.239257943468576, crossings_at_threshold: 0, expected_per_hour: 0.003636012303343177, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 14.824019286360947, level: 12.35334940530079, method: tail, mean: 3.1111848778766937, stddev: 1.2845449404147928, max_statistic: 12.102893676298837, crossings_at_threshold: 0, expected_per_hour: 0.1091363201794793, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 5.492874860546549, level: 4.5773957171221245, method: tail, mean: 1.2111097086752947, stddev: 0.3492750591086479, max_statistic: 4.629559770878481, crossings_at_threshold: 0, expected_per_hour: 0.11749933389552891, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 5.2832505169857145, level: 4.402708764154762, method: tail, mean: 1.2268962624516266, stddev: 0.3631482260877916, max_statistic: 4.398734782635285, crossings_at_threshold: 0, expected_per_hour: 0.09050533281187062, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 5.207268754587787, level: 4.339390628823156, method: tail, mean: 1.1985408097927366, stddev: 0.35758546090889076, max_statistic: 4.066740633629435, crossings_at_threshold: 0, expected_per_hour: 0.08716110281198654, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 13.137990580875508, level: 10.948325484062924, method: tail, mean: 2.5583294727697234, stddev: 1.0087957493095447, max_statistic: 11.012394479946305, crossings_at_threshold: 0, expected_per_hour: 0.15264301122461194, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 75.71436674257826, level: 63.09530561881522, method: tail, mean: 11.60181272975044, stddev: 4.19001003387566, max_statistic: 64.63033908071048, crossings_at_threshold: 0, expected_per_hour: 0.04961288592347563, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 14.82928654896564, level: 12.357738790804701, method: tail, mean: 3.096887417797271, stddev: 1.0497923961819076, max_statistic: 13.855798911766568, crossings_at_threshold: 0, expected_per_hour: 0.06954826744216146, collapse_of: increment}
