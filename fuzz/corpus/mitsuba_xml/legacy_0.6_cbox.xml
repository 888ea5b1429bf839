<?xml version="1.0" encoding="utf-8"?>
<!-- A Cornell box in the style of Bitterli's "Rendering Resources": Mitsuba 0.6 syntax
     (camelCase names, toWorld, strictNormals, an ldrfilm with gamma 2.2 and a tent filter). -->
<scene version="0.6.0">
	<integrator type="path">
		<integer name="maxDepth" value="65"/>
		<boolean name="strictNormals" value="true"/>
	</integrator>

	<sensor type="perspective">
		<float name="farClip" value="100"/>
		<float name="nearClip" value="0.1"/>
		<string name="fovAxis" value="smaller"/>
		<float name="fov" value="39.3077"/>
		<transform name="toWorld">
			<lookat origin="0, 1, 3.9" target="0, 1, 0" up="0, 1, 0"/>
		</transform>

		<sampler type="independent">
			<integer name="sampleCount" value="4"/>
		</sampler>

		<film type="ldrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<string name="fileFormat" value="png"/>
			<string name="pixelFormat" value="rgb"/>
			<float name="gamma" value="2.2"/>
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
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="90"/>
			<translate y="2"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<translate y="1" z="-1"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate y="1" angle="90"/>
			<translate x="-1" y="1"/>
		</transform>
		<ref id="LeftWall"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<rotate y="1" angle="-90"/>
			<translate x="1" y="1"/>
		</transform>
		<ref id="RightWall"/>
	</shape>
	<shape type="cube">
		<transform name="toWorld">
			<scale x="0.3" y="0.6" z="0.3"/>
			<rotate y="1" angle="20"/>
			<translate x="-0.35" y="0.6" z="-0.3"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="cube">
		<transform name="toWorld">
			<scale value="0.3"/>
			<rotate y="1" angle="-17"/>
			<translate x="0.33" y="0.3" z="0.35"/>
		</transform>
		<ref id="Floor"/>
	</shape>
	<shape type="rectangle">
		<transform name="toWorld">
			<scale x="0.23" y="0.19"/>
			<rotate x="1" angle="90"/>
			<translate y="1.98" z="-0.03"/>
		</transform>
		<ref id="Light"/>
		<emitter type="area">
			<rgb name="radiance" value="17, 12, 4"/>
			<float name="samplingWeight" value="1"/>
		</emitter>
	</shape>
</scene>
