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
  - {channel: "mag_x", threshold: 363.8169169122741, level: 303.1807640935618, method: tail, mean: 27.098333647014044, stddev: 44.017140874367854, max_statistic: 327.3970005905227, crossings_at_threshold: 0, expected_per_hour: 0.002040912143605158}
  - {channel: "mag_y", threshold: 1365.93716703735, level: 1138.2809725311251, method: tail, mean: 212.4741315707653, stddev: 227.61283154320623, max_statistic: 1117.7975955056181, crossings_at_threshold: 0, expected_per_hour: 0.0033523145496759965}
  - {channel: "mag_z", threshold: 1182.5463898113203, level: 985.455324842767, method: tail, mean: 170.01446993902746, stddev: 193.59562912307834, max_statistic: 1002.27026277261, crossings_at_threshold: 0, expected_per_hour: 0.001863952625699525}
  - {channel: "gps_x", threshold: 4779.018868646648, level: 3982.5157238722068, method: tail, mean: 874.253107788547, stddev: 917.2748864269385, max_statistic: 3892.703680118717, crossings_at_threshold: 0, expected_per_hour: 0.0017614659442534352}
  - {channel: "gps_y", threshold: 18.301811173695665, level: 15.251509311413056, method: tail, mean: 0.7554145358896446, stddev: 1.0778035485649378, max_statistic: 14.890948822797538, crossings_at_threshold: 0, expected_per_hour: 0.21241434143950558}
  - {channel: "gps_z", threshold: 14.06351547417615, level: 11.719596228480125, method: tail, mean: 0.6955370128338082, stddev: 0.9844585233816493, max_statistic: 14.31497563041948, crossings_at_threshold: 1, expected_per_hour: 0.13697753159143677}
  - {channel: "gyro_x.flat", threshold: 3.380143827178979, level: 2.8167865226491493, method: tail, mean: 1.229728064126864, stddev: 0.3218155911124782, max_statistic: 2.8469602860960124, crossings_at_threshold: 0, expected_per_hour: 0.04345004570040417}
  - {channel: "gyro_y.flat", threshold: 1.252201348576549, level: 1.043501123813791, method: tail, mean: 0.32332093449957316, stddev: 0.14412133456341703, max_statistic: 1.1064158491621692, crossings_at_threshold: 0, expected_per_hour: 0.024021085889578908}
  - {channel: "gyro_z.flat", threshold: 2.1567248370587104, level: 1.7972706975489254, method: tail, mean: 0.1529307345106775, stddev: 0.26786984486208504, max_statistic: 1.782285662002769, crossings_at_threshold: 0, expected_per_hour: 0.01711921587974822}
  - {channel: "acc_x.flat", threshold: 1.3577332740921904, level: 1.1314443950768254, method: tail, mean: 0.5638851314654632, stddev: 0.10979628072393963, max_statistic: 1.1252370521771207, crossings_at_threshold: 0, expected_per_hour: 0.005897106315817761}
  - {channel: "acc_y.flat", threshold: 1.7004886828820587, level: 1.4170739024017156, method: tail, mean: 0.7226166112016842, stddev: 0.13570266493317204, max_statistic: 1.4718747456553427, crossings_at_threshold: 0, expected_per_hour: 0.0023783399548645457}
  - {channel: "acc_z.flat", threshold: 6.888866656698198, level: 5.7407222139151655, method: tail, mean: 1.4670748136512413, stddev: 0.5866744245337528, max_statistic: 5.569653356802726, crossings_at_threshold: 0, expected_per_hour: 0.06615232194935457}
  - {channel: "mag_x.flat", threshold: 1.5760850989030726, level: 1.313404249085894, method: tail, mean: 0.2888856539967635, stddev: 0.24736502790499396, max_statistic: 1.319321027509113, crossings_at_threshold: 0, expected_per_hour: 0.01369810411645491}
  - {channel: "mag_y.flat", threshold: 1.381673841979294, level: 1.1513948683160784, method: tail, mean: 0.06683564592071564, stddev: 0.13365126481548792, max_statistic: 1.107869064650554, crossings_at_threshold: 0, expected_per_hour: 0.1140399503747266}
  - {channel: "mag_z.flat", threshold: 1.7405918459604426, level: 1.4504932049670356, method: tail, mean: 0.10400495225590127, stddev: 0.18857003888851578, max_statistic: 1.4360922970946624, crossings_at_threshold: 0, expected_per_hour: 0.13826079743514713}
  - {channel: "gps_x.flat", threshold: 0.7609650741082211, level: 0.634137561756851, method: tail, mean: 0.0254391445570299, stddev: 0.06357328528408922, max_statistic: 0.6158146810586579, crossings_at_threshold: 0, expected_per_hour: 0.2237326711610899}
  - {channel: "gps_y.flat", threshold: 6.293593883687678, level: 5.244661569739732, method: tail, mean: 1.432910322326412, stddev: 0.4476168837060168, max_statistic: 5.382836663864529, crossings_at_threshold: 0, expected_per_hour: 0.18393126070565388}
  - {channel: "gps_z.flat", threshold: 5.796857828815369, level: 4.830714857346141, method: tail, mean: 1.5569324980343917, stddev: 0.465814373813002, max_statistic: 5.757760517249145, crossings_at_threshold: 0, expected_per_hour: 0.0828360935897704}
