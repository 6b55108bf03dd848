<?xml version="1.0" encoding="UTF-8"?>
<WindowElement xmlns="http://windows.lbl.gov">
<WindowElementType>System</WindowElementType>
<FileType>BSDF</FileType>
<Optical>
<Layer>
	<Material>
		<Name>custom</Name>
		<Manufacturer>tests</Manufacturer>
		<Thickness unit="Meter">0.01</Thickness>
		<Width unit="Meter">1</Width>
		<Height unit="Meter">1</Height>
	</Material>
	<Geometry format="MGF"><MGFblock unit="Meter">v c =
	p 0 0 -.005
sph c .004
</MGFblock></Geometry>
	<DataDefinition>
		<IncidentDataStructure>Columns</IncidentDataStructure>
		<AngleBasis>
			<AngleBasisName>Tiny</AngleBasisName>
			<AngleBasisBlock>
				<Theta>2.25</Theta>
				<nPhis>1</nPhis>
				<ThetaBounds>
					<LowerTheta>0</LowerTheta>
					<UpperTheta>4.5</UpperTheta>
				</ThetaBounds>
			</AngleBasisBlock>
			<AngleBasisBlock>
				<Theta>22.25</Theta>
				<nPhis>4</nPhis>
				<ThetaBounds>
					<LowerTheta>4.5</LowerTheta>
					<UpperTheta>40</UpperTheta>
				</ThetaBounds>
			</AngleBasisBlock>
			<AngleBasisBlock>
				<Theta>65.0</Theta>
				<nPhis>6</nPhis>
				<ThetaBounds>
					<LowerTheta>40</LowerTheta>
					<UpperTheta>90</UpperTheta>
				</ThetaBounds>
			</AngleBasisBlock>
		</AngleBasis>
	</DataDefinition>
	<WavelengthData>
		<LayerNumber>System</LayerNumber>
		<Wavelength unit="Integral">Visible</Wavelength>
		<WavelengthDataBlock>
			<WavelengthDataDirection>Reflection Front</WavelengthDataDirection>
			<ColumnAngleBasis>Tiny</ColumnAngleBasis>
			<RowAngleBasis>Tiny</RowAngleBasis>
			<ScatteringDataType>BTDF</ScatteringDataType>
			<ScatteringData>
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
	2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02,6.0000e-02,2.0000e-02,4.0000e-02
			</ScatteringData>
		</WavelengthDataBlock>
	</WavelengthData>
</Layer>
</Optical>
</WindowElement>
