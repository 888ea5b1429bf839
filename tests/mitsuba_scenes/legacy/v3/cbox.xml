<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell box in the style of Bitterli's "Rendering Resources": the same scene as
     v0.6/cbox.xml, in Mitsuba 3 syntax. -->
<scene version="3.0.0">
	<integrator type="path">
		<integer name="max_depth" value="65"/>
	</integrator>

	<sensor type="perspective">
		<float name="far_clip" value="100"/>
		<float name="near_clip" value="0.1"/>
		<string name="fov_axis" value="smaller"/>
		<float name="fov" value="39.3077"/>
		<transform name="to_world">
			<lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/>
		</transform>

		<sampler type="independent">
			<integer name="sample_count" value="4"/>
		</sampler>

		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<string name="pixel_format" value="rgb"/>
			<boolean name="banner" value="false"/>
			<rfilter type="tent"/>
		</film>
	</sensor>

	<bsdf type="twosided" id="LeftWall">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.63, 0.065, 0.05"/>
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="RightWall">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.14, 0.45, 0.091"/>
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="Floor">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.725, 0.71, 0.68"/>
		</bsdf>
	</bsdf>
	<bsdf type="twosided" id="Light">
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0"/>
		</bsdf>
	</bsdf>

	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="-90"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate x="1" angle="90"/>
			<translate y="2"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<translate y="1" z="-1"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate y="1" angle="90"/>
			<translate x="-1" y="1"/>
		</transform>
		<ref id="LeftWall"/>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<rotate y="1" angle="-90"/>
			<translate x="1" y="1"/>
		</transform>
		<ref id="RightWall"/>
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale x="0.3" y="0.6" z="0.3"/>
			<rotate y="1" angle="20"/>
			<translate x="-0.35" y="0.6" z="-0.3"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="cube">
		<transform name="to_world">
			<scale value="0.3"/>
			<rotate y="1" angle="-17"/>
			<translate x="0.33" y="0.3" z="0.35"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="to_world">
			<scale x="0.23" y="0.19"/>
			<rotate x="1" angle="90"/>
			<translate y="1.98" z="-0.03"/>
		</transform>
		<ref id="Light"/>
		<emitter type="area">
			<rgb name="radiance" value="17, 12, 4"/>
		</emitter>
	</shape>
</scene>
