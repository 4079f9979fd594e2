format_version: 1
structure: dedicated
detector: {type: threshold, persistence: 1, cusum_drift: 0.5, glr_window: 50}
false_alarms_per_hour: 1
margin: 1.2
min_tail_events: 5
hours: 1.105611111111111
runs: 20
channels:
  - {channel: "gyro_x", threshold: 292.36735556409565, level: 243.6394629700797, method: tail, mean: 1.2616756977860104, stddev: 6.219842710561342, max_statistic: 238.88873177008452, crossings_at_threshold: 0, expected_per_hour: 0.08402328966122867}
  - {channel: "gyro_y", threshold: 315.0547480559076, level: 262.54562337992303, method: tail, mean: 4.174052708167664, stddev: 8.317641702397149, max_statistic: 278.84996246488424, crossings_at_threshold: 0, expected_per_hour: 0.12768651463611497}
  - {channel: "gyro_z", threshold: 389.5262247387321, level: 324.60518728227675, method: tail, mean: 37.81630954910667, stddev: 33.51595588251808, max_statistic: 309.1771449164962, crossings_at_threshold: 0, expected_per_hour: 0.1368444644299174}
  - {channel: "acc_x", threshold: 45.59978421955406, level: 37.99982018296172, method: tail, mean: 1.8397479156509673, stddev: 2.5860932570020054, max_statistic: 36.53260410603013, crossings_at_threshold: 0, expected_per_hour: 0.0853664769740122}
  - {channel: "acc_y", threshold: 83.87620528614309, level: 69.89683773845258, method: tail, mean: 1.4362691293882823, stddev: 2.111409666244072, max_statistic: 69.12090084616996, crossings_at_threshold: 0, expected_per_hour: 0.2618019709442707}
  - {channel: "acc_z", threshold: 34.35963506714992, level: 28.633029222624934, method: tail, mean: 0.7971608291539218, stddev: 1.2635644448240833, max_statistic: 35.172831332520126, crossings_at_threshold: 1, expected_per_hour: 0.1595521106422301}
  - {channel: "mag_x", threshold: 367.241003412485, level: 306.0341695104042, method: tail, mean: 27.098333647014044, stddev: 44.017140874367854, max_statistic: 327.3970005905227, crossings_at_threshold: 0, expected_per_hour: 0.0014385061808933168}
  - {channel: "mag_y", threshold: 1365.93716703735, level: 1138.2809725311251, method: tail, mean: 212.4741315707653, stddev: 227.61283154320623, max_statistic: 1117.7975955056181, crossings_at_threshold: 0, expected_per_hour: 0.0033523145496759965}
  - {channel: "mag_z", threshold: 1182.5463898113203, level: 985.455324842767, method: tail, mean: 170.01446993902746, stddev: 193.59562912307834, max_statistic: 1002.27026277261, crossings_at_threshold: 0, expected_per_hour: 0.001863952625699525}
  - {channel: "gps_x", threshold: 4779.018868646648, level: 3982.5157238722068, method: tail, mean: 874.253107788547, stddev: 917.2748864269385, max_statistic: 3892.703680118717, crossings_at_threshold: 0, expected_per_hour: 0.0017614659442534352}
  - {channel: "gps_y", threshold: 18.301811173695665, level: 15.251509311413056, method: tail, mean: 0.7554145358896446, stddev: 1.0778035485649378, max_statistic: 14.890948822797538, crossings_at_threshold: 0, expected_per_hour: 0.21241434143950558}
  - {channel: "gps_z", threshold: 14.9020915594696, level: 12.418409632891334, method: tail, mean: 0.6955370128338082, stddev: 0.9844585233816493, max_statistic: 14.31497563041948, crossings_at_threshold: 0, expected_per_hour: 0.0672622327689452}
  - {channel: "gyro_x.flat", threshold: 5.248605351222717, level: 4.373837792685598, method: tail, mean: 1.8026033183875096, stddev: 0.3599512694442674, max_statistic: 4.45169426379262, crossings_at_threshold: 0, expected_per_hour: 0.017390867075209558, collapse_of: increment}
  - {channel: "gyro_y.flat", threshold: 2.2078610630559274, level: 1.839884219213273, method: tail, mean: 0.7397330020189197, stddev: 0.1507979858477982, max_statistic: 1.7635995695206335, crossings_at_threshold: 0, expected_per_hour: 0.054792552993019564, collapse_of: increment}
  - {channel: "gyro_z.flat", threshold: 5.980670330266363, level: 4.983891941888635, method: tail, mean: 1.9757337094758685, stddev: 0.45061814371404635, max_statistic: 5.8050552145326, crossings_at_threshold: 0, expected_per_hour: 0.013593418148284958, collapse_of: increment}
  - {channel: "acc_x.flat", threshold: 2.096832066179033, level: 1.7473600551491941, method: tail, mean: 0.7477917289960861, stddev: 0.14987996952245675, max_statistic: 1.7755650932536253, crossings_at_threshold: 0, expected_per_hour: 0.014726159503061284, collapse_of: increment}
  - {channel: "acc_y.flat", threshold: 2.760873677172574, level: 2.3007280643104786, method: tail, mean: 1.0181537273218813, stddev: 0.2118824878373558, max_statistic: 2.283032817009017, crossings_at_threshold: 0, expected_per_hour: 0.0036360123033430673, collapse_of: increment}
  - {channel: "acc_z.flat", threshold: 18.025865517597648, level: 15.02155459799804, method: tail, mean: 3.7831710230292273, stddev: 1.5619943484916428, max_statistic: 14.717002829554577, crossings_at_threshold: 0, expected_per_hour: 0.10913632017947872, collapse_of: increment}
  - {channel: "mag_x.flat", threshold: 3.7526966487538895, level: 3.127247207294908, method: tail, mean: 0.8274223353718532, stddev: 0.238622465846564, max_statistic: 3.1628853521073714, crossings_at_threshold: 0, expected_per_hour: 0.11749933389552798, collapse_of: increment}
  - {channel: "mag_y.flat", threshold: 4.444369445295344, level: 3.703641204412787, method: tail, mean: 1.0320881517649572, stddev: 0.3054871002138084, max_statistic: 3.7002982166092426, crossings_at_threshold: 0, expected_per_hour: 0.0905053328118719, collapse_of: increment}
  - {channel: "mag_z.flat", threshold: 3.274343111729972, level: 2.7286192597749768, method: tail, mean: 0.7536453426210513, stddev: 0.2248505974948462, max_statistic: 2.557176287316678, crossings_at_threshold: 0, expected_per_hour: 0.08716110281198546, collapse_of: increment}
  - {channel: "gps_x.flat", threshold: 15.356047369989163, level: 12.796706141657637, method: tail, mean: 2.9902463645450745, stddev: 1.1791084197903856, max_statistic: 12.871591759033928, crossings_at_threshold: 0, expected_per_hour: 0.15264301122461219, collapse_of: increment}
  - {channel: "gps_y.flat", threshold: 36.53978313223597, level: 30.449819276863305, method: tail, mean: 5.599039380824754, stddev: 2.0221004882767715, max_statistic: 31.190627028568866, crossings_at_threshold: 0, expected_per_hour: 0.04961288592347545, collapse_of: increment}
  - {channel: "gps_z.flat", threshold: 49.012224279354726, level: 40.843520232795605, method: tail, mean: 10.235512017913566, stddev: 3.4696652599191506, max_statistic: 45.79475361749687, crossings_at_threshold: 0, expected_per_hour: 0.06954826744216214, collapse_of: increment}
