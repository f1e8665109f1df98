<?xml version="1.0" encoding="UTF-8" standalone="yes" ?>
<!DOCTYPE boost_serialization>
<boost_serialization signature="serialization::archive" version="9">
<tracklets class_id="0" tracking_level="0" version="0">
	<count>1</count>
	<item_version>1</item_version>
	<item class_id="1" tracking_level="0" version="1">
		<objectType>Car</objectType>
		<h>1.29999995</h>
		<w>2</w>
		<l>4.30000019</l>
		<first_frame>0</first_frame>
		<poses class_id="2" tracking_level="0" version="0">
			<count>2</count>
			<item_version>2</item_version>
			<item class_id="3" tracking_level="0" version="2">
				<tx>-35.5293029</tx>
				<ty>-5.02696571</ty>
				<tz>-1.73</tz>
				<rx>0</rx>
				<ry>0</ry>
				<rz>3.10571981</rz>
				<state>0</state>
				<occlusion>0</occlusion>
				<occlusion_kf>0</occlusion_kf>
				<truncation>2</truncation>
				<amt_occlusion>-1</amt_occlusion>
				<amt_occlusion_kf>-1</amt_occlusion_kf>
				<amt_border_l>-1</amt_border_l>
				<amt_border_r>-1</amt_border_r>
				<amt_border_kf>-1</amt_border_kf>
			</item>
			<item>
				<tx>-36.3293029</tx>
				<ty>-5.02696571</ty>
				<tz>-1.73</tz>
				<rx>0</rx>
				<ry>0</ry>
				<rz>3.10571981</rz>
				<state>0</state>
				<occlusion>0</occlusion>
				<occlusion_kf>0</occlusion_kf>
				<truncation>2</truncation>
				<amt_occlusion>-1</amt_occlusion>
				<amt_occlusion_kf>-1</amt_occlusion_kf>
				<amt_border_l>-1</amt_border_l>
				<amt_border_r>-1</amt_border_r>
				<amt_border_kf>-1</amt_border_kf>
			</item>
		</poses>
		<finished>1</finished>
	</item>
</tracklets>
</boost_serialization>
