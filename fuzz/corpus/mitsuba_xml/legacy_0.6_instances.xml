<?xml version="1.0" encoding="utf-8"?>
<!-- Meshes and instancing in Mitsuba 0.6 syntax: a shapegroup of an OBJ pyramid with
     maxSmoothAngle 0 (faceted) instanced twice, a second pyramid smoothed below 30°, a
     mixturebsdf, and the primary sample space MLT integrator with its 0.6 options. -->
<scene version="0.6.0">
	<integrator type="pssmlt">
		<integer name="maxDepth" value="5"/>
		<boolean name="bidirectional" value="true"/>
		<integer name="luminanceSamples" value="100000"/>
		<float name="pLarge" value="0.3"/>
		<boolean name="twoStage" value="false"/>
	</integrator>

	<sensor type="perspective">
		<float name="fov" value="45"/>
		<transform name="toWorld">
			<lookat origin="0, 1.5, 4" target="0, 0.4, 0" up="0, 1, 0"/>
		</transform>
		<sampler type="independent">
			<integer name="sampleCount" value="4"/>
		</sampler>
		<film type="hdrfilm">
			<integer name="width" value="32"/>
			<integer name="height" value="24"/>
			<rfilter type="box"/>
		</film>
	</sensor>

	<bsdf type="mixturebsdf" id="mixed">
		<string name="weights" value="0.25, 0.75"/>
		<bsdf type="diffuse">
			<rgb name="reflectance" value="0.7, 0.2, 0.2"/>
		</bsdf>
		<bsdf type="plastic">
			<rgb name="diffuseReflectance" value="0.2, 0.3, 0.7"/>
		</bsdf>
	</bsdf>

	<shape type="shapegroup" id="pyramids">
		<shape type="obj">
			<string name="filename" value="../../meshes/pyramid.obj"/>
			<float name="maxSmoothAngle" value="0"/>
			<ref id="mixed"/>
		</shape>
	</shape>

	<shape type="instance">
		<ref id="pyramids"/>
		<transform name="toWorld">
			<translate x="-0.8"/>
		</transform>
	</shape>
	<shape type="instance">
		<ref id="pyramids"/>
		<transform name="toWorld">
			<rotate y="1" angle="45"/>
			<translate x="0.8"/>
		</transform>
	</shape>

	<shape type="obj">
		<string name="filename" value="../../meshes/pyramid.obj"/>
		<float name="maxSmoothAngle" value="30"/>
		<boolean name="flipTexCoords" value="false"/>
		<transform name="toWorld">
			<scale value="0.5"/>
			<translate z="1"/>
		</transform>
	</shape>

	<shape type="rectangle">
		<transform name="toWorld">
			<rotate x="1" angle="-90"/>
			<scale value="3"/>
		</transform>
		<bsdf type="diffuse"/>
	</shape>

	<emitter type="point">
		<point name="position" x="1" y="3" z="2"/>
		<rgb name="intensity" value="12"/>
	</emitter>
</scene>
